#include "core/identifier.h"

#include <algorithm>
#include <iterator>

namespace rlfj {

bool IsCppKeyword(std::string_view name) {
  // C++20 keywords and alternative tokens ([lex.key], [lex.digraph]).
  static constexpr std::string_view kKeywords[] = {
      "alignas", "alignof", "and", "and_eq", "asm", "auto", "bitand", "bitor", "bool", "break", "case", "catch",
      "char", "char8_t", "char16_t", "char32_t", "class", "compl", "concept", "const", "consteval", "constexpr",
      "constinit", "const_cast", "continue", "co_await", "co_return", "co_yield", "decltype", "default", "delete",
      "do", "double", "dynamic_cast", "else", "enum", "explicit", "export", "extern", "false", "float", "for",
      "friend", "goto", "if", "inline", "int", "long", "mutable", "namespace", "new", "noexcept", "not", "not_eq",
      "nullptr", "operator", "or", "or_eq", "private", "protected", "public", "register", "reinterpret_cast",
      "requires", "return", "short", "signed", "sizeof", "static", "static_assert", "static_cast", "struct",
      "switch", "template", "this", "thread_local", "throw", "true", "try", "typedef", "typeid", "typename",
      "union", "unsigned", "using", "virtual", "void", "volatile", "wchar_t", "while", "xor", "xor_eq", "main",
      "std", "NULL", "assert"};
  return std::find(std::begin(kKeywords), std::end(kKeywords), name) != std::end(kKeywords);
}

std::string IdentifierProblem(std::string_view name) {
  if (name.empty()) return "empty name";
  if (name.size() > 64) return "longer than 64 characters";
  auto alpha = [](char c) { return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || c == '_'; };
  auto digit = [](char c) { return c >= '0' && c <= '9'; };
  if (!alpha(name[0])) return "must start with a letter or '_' (it becomes a C++ identifier)";
  for (char c : name)
    if (!alpha(c) && !digit(c)) return "only letters, digits and '_' are allowed (it becomes a C++ identifier)";
  if (name.find("__") != std::string_view::npos || (name.size() > 1 && name[0] == '_' && name[1] >= 'A' && name[1] <= 'Z'))
    return "reserved in C++ ('__' or '_' followed by a capital)";
  if (IsCppKeyword(name)) return "a C++ keyword or standard name";
  return "";
}

}  // namespace rlfj
