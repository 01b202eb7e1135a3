#ifndef RLFJ_CORE_INPUT_ERROR_H_
#define RLFJ_CORE_INPUT_ERROR_H_

#include <stdexcept>
#include <string>

namespace rlfj {

// An error in a user-supplied file: names the file, the line (1-based; an
// error about the whole file, or one whose line is not known, names line 1,
// so that every message reads FILE:LINE:) and the key path (e.g.
// "links[2].dh.alpha") and says what is wrong.
class InputError : public std::runtime_error {
 public:
  InputError(std::string file, int line, std::string key, const std::string& message)
      : std::runtime_error(Format(file, line > 0 ? line : 1, key, message)),
        file_(std::move(file)),
        line_(line > 0 ? line : 1),
        key_(std::move(key)) {}

  const std::string& file() const { return file_; }
  int line() const { return line_; }
  const std::string& key() const { return key_; }

 private:
  static std::string Format(const std::string& file, int line, const std::string& key,
                            const std::string& message) {
    std::string s = file;
    if (line > 0) s += ":" + std::to_string(line);
    s += ": ";
    if (!key.empty()) s += "'" + key + "': ";
    return s + message;
  }
  std::string file_;
  int line_;
  std::string key_;
};

}  // namespace rlfj

#endif  // RLFJ_CORE_INPUT_ERROR_H_
