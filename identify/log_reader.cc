#include "identify/log_reader.h"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string_view>

#include "core/input_error.h"
#include "core/number.h"
#include "core/utf8.h"

namespace rlfj::identify {
namespace {

std::string_view Trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> SplitFields(std::string_view line) {
  std::vector<std::string_view> fields;
  size_t start = 0;
  for (;;) {
    const size_t comma = line.find(',', start);
    fields.push_back(
        Trim(line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start)));
    if (comma == std::string_view::npos) return fields;
    start = comma + 1;
  }
}

int IndexOf(const std::vector<std::string>& header, const std::string& name) {
  for (size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return static_cast<int>(i);
  return -1;
}

bool HasPrefixColumns(const std::vector<std::string>& header, const std::string& prefix, int count) {
  return !ResolveJointColumns(header, prefix, count).empty();
}

std::string HeaderList(const std::vector<std::string>& header) {
  std::string s;
  for (size_t i = 0; i < header.size() && i < 40; ++i) s += (i ? ", " : "") + header[i];
  if (header.size() > 40) s += ", ...";
  return s;
}

// The columns of one joint signal, or InputError at the header line.
std::vector<int> RequireJointColumns(const std::string& file, const std::vector<std::string>& header,
                                     const std::string& what, const std::string& spec, int count,
                                     std::vector<std::string>* names) {
  *names = ResolveJointColumns(header, spec, count);
  if (names->empty()) {
    const bool list = spec.find(',') != std::string::npos;
    const std::string expected = list ? "the " + std::to_string(count) + " columns '" + spec + "'"
                                      : "columns " + spec + "1.." + spec + std::to_string(count) + " (or " + spec +
                                            "[0].." + spec + "[" + std::to_string(count - 1) + "])";
    // Name the first missing column as the key, so that the message points at it.
    std::string missing = spec;
    if (!list) {
      for (int i = 0; i < count; ++i)
        if (IndexOf(header, spec + std::to_string(i + 1)) < 0) {
          missing = spec + std::to_string(i + 1);
          break;
        }
    }
    throw InputError(file, 1, missing,
                     "missing " + what + " column: expected " + expected + "; the header has: " + HeaderList(header));
  }
  std::vector<int> index;
  for (const std::string& n : *names) index.push_back(IndexOf(header, n));
  return index;
}

}  // namespace

std::vector<std::string> ResolveJointColumns(const std::vector<std::string>& header, const std::string& spec,
                                             int count) {
  std::vector<std::string> names;
  if (spec.find(',') != std::string::npos) {
    for (std::string_view f : SplitFields(spec)) names.emplace_back(f);
    if (static_cast<int>(names.size()) != count) return {};
  } else {
    for (int style = 0; style < 2 && static_cast<int>(names.size()) != count; ++style) {
      names.clear();
      for (int i = 0; i < count; ++i) {
        const std::string name = style == 0 ? spec + std::to_string(i + 1) : spec + "[" + std::to_string(i) + "]";
        if (IndexOf(header, name) < 0) break;
        names.push_back(name);
      }
    }
  }
  if (static_cast<int>(names.size()) != count) return {};
  for (const std::string& n : names)
    if (IndexOf(header, n) < 0) return {};
  return names;
}

ExperimentLog ReadExperimentLog(const std::string& path, int dof, const LogColumnSpec& spec) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "", "cannot open the log");
  ExperimentLog log;
  log.file = path;

  std::string line;
  if (!std::getline(in, line) || Trim(line).empty())
    throw InputError(path, 1, "", "empty log: expected a header line of column names");
  if (const std::size_t bad = FirstInvalidUtf8(line); bad != std::string::npos)
    throw InputError(path, 1, "", "invalid UTF-8 in the header at column " + std::to_string(bad + 1));
  for (std::string_view f : SplitFields(line)) log.columns.emplace_back(f);

  log.time_column = spec.time;
  const int t_col = IndexOf(log.columns, spec.time);
  if (t_col < 0)
    throw InputError(path, 1, spec.time,
                     "missing time column '" + spec.time + "'; the header has: " + HeaderList(log.columns));
  const std::string q_spec = !spec.q.empty() ? spec.q : (HasPrefixColumns(log.columns, "q_meas", dof) ? "q_meas" : "q");
  const std::string q_m_spec =
      !spec.q_m.empty() ? spec.q_m : (HasPrefixColumns(log.columns, "q_m_meas", dof) ? "q_m_meas" : "q_m");
  const std::vector<int> q_cols =
      RequireJointColumns(path, log.columns, "link position q", q_spec, dof, &log.q_columns);
  const std::vector<int> q_m_cols =
      RequireJointColumns(path, log.columns, "motor position q_m", q_m_spec, dof, &log.q_m_columns);
  const std::vector<int> u_cols = RequireJointColumns(path, log.columns, "torque u", spec.u, dof, &log.u_columns);

  // Parse only the columns that are used; the row is kept whole for the last
  // line (final controller estimates) only.
  std::vector<int> wanted(log.columns.size(), -1);  // column -> slot in `values`
  std::vector<int> slots = {t_col};
  slots.insert(slots.end(), q_cols.begin(), q_cols.end());
  slots.insert(slots.end(), q_m_cols.begin(), q_m_cols.end());
  slots.insert(slots.end(), u_cols.begin(), u_cols.end());
  for (size_t s = 0; s < slots.size(); ++s) {
    const size_t c = static_cast<size_t>(slots[s]);
    if (wanted[c] >= 0)
      throw InputError(path, 1, log.columns[c], "column '" + log.columns[c] + "' is given for two signals");
    wanted[c] = static_cast<int>(s);
  }
  std::vector<std::vector<double>> values;  // per slot
  values.resize(slots.size());

  std::string last_line;
  std::vector<int> row_line;  // file line of each row, for messages
  int line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    if (Trim(line).empty()) continue;
    const bool complete = !in.eof();
    const std::vector<std::string_view> fields = SplitFields(line);
    if (fields.size() != log.columns.size()) {
      if (!complete) {  // the writer stopped in the middle of this line
        ++log.dropped_trailing_rows;
        break;
      }
      throw InputError(path, line_no, "",
                       "the line has " + std::to_string(fields.size()) + " fields, the header has " +
                           std::to_string(log.columns.size()));
    }
    for (size_t c = 0; c < fields.size(); ++c) {
      const int slot = wanted[c];
      if (slot < 0) continue;
      const std::string_view f = fields[c];
      const std::string at = "column " + std::to_string(c + 1) + " (byte " +
                             std::to_string(f.data() - line.data() + 1) + " of the line)";
      const ParsedNumber p = ParseFiniteNumber(f);
      if (!p.ok) {
        std::string lower(f);
        for (char& ch : lower) ch = static_cast<char>(ch >= 'A' && ch <= 'Z' ? ch - 'A' + 'a' : ch);
        const bool nonfinite = lower.find("inf") != std::string::npos || lower.find("nan") != std::string::npos ||
                               p.error != "not a number";
        throw InputError(path, line_no, log.columns[c],
                         at + ": '" + std::string(f.substr(0, 40)) + "' " +
                             (nonfinite ? "is not a finite double (every t, q, q_m and u value must be finite): " +
                                              p.error
                                        : "is not a number"));
      }
      values[static_cast<size_t>(slot)].push_back(p.value);
    }
    last_line = line;
    row_line.push_back(line_no);
  }

  std::vector<double>& t = values[0];
  long N = static_cast<long>(t.size());
  for (long k = 1; k < N; ++k)
    if (!(t[k] > t[k - 1])) {
      throw InputError(
          path, row_line[static_cast<size_t>(k)], spec.time,
          "time does not increase: t = " + std::to_string(t[k]) + " after t = " + std::to_string(t[k - 1]));
    }
  if (N >= 3) {
    const double T = t[1] - t[0];
    // `rlfj simulate` logs t_final, which may end a shorter interval.
    if (std::abs((t[N - 1] - t[N - 2]) - T) > 1e-6 * T && (t[N - 1] - t[N - 2]) < T) {
      for (auto& v : values) v.pop_back();
      --N;
      ++log.dropped_trailing_rows;
    }
    for (long k = 2; k < N; ++k)
      if (std::abs((t[k] - t[k - 1]) - T) > 1e-6 * T)
        throw InputError(path, row_line[static_cast<size_t>(k)], spec.time,
                         "non-uniform sampling: interval " + std::to_string(t[k] - t[k - 1]) +
                             " s, the log starts with " + std::to_string(T) +
                             " s (identification filters need a uniform sample rate)");
    log.sample_period = (t[N - 1] - t[0]) / static_cast<double>(N - 1);
  }
  if (N < kMinLogSamples)
    throw InputError(
        path, row_line.empty() ? 1 : row_line.back(), "",
        "too few samples: " + std::to_string(N) + " rows, at least " + std::to_string(kMinLogSamples) + " are needed");

  log.t = std::move(t);
  log.q.resize(N, dof);
  log.q_m.resize(N, dof);
  log.u.resize(N, dof);
  for (int i = 0; i < dof; ++i)
    for (long k = 0; k < N; ++k) {
      log.q(k, i) = values[static_cast<size_t>(1 + i)][static_cast<size_t>(k)];
      log.q_m(k, i) = values[static_cast<size_t>(1 + dof + i)][static_cast<size_t>(k)];
      log.u(k, i) = values[static_cast<size_t>(1 + 2 * dof + i)][static_cast<size_t>(k)];
    }

  if (spec.zoh_period >= 0) {
    log.zoh_period = spec.zoh_period;
  } else if (HasPrefixColumns(log.columns, "u_cmd", dof)) {
    log.zoh_period = log.sample_period;
    const std::filesystem::path meta = std::filesystem::path(path).parent_path() / "meta.json";
    std::ifstream meta_in(meta);
    const nlohmann::json j = meta_in ? nlohmann::json::parse(meta_in, nullptr, false) : nlohmann::json();
    if (j.is_object() && j.contains("options") && j["options"].contains("sample_rate") &&
        j["options"]["sample_rate"].is_number() && j["options"]["sample_rate"].get<double>() > 0)
      log.zoh_period = 1 / j["options"]["sample_rate"].get<double>();
  }

  // The last row as a whole (unparsable or non-finite entries of unused
  // columns become NaN: they are only ever reported).
  for (std::string_view f : SplitFields(last_line)) {
    double v = std::nan("");
    std::from_chars(f.data(), f.data() + f.size(), v);
    log.last_row.push_back(v);
  }
  return log;
}

}  // namespace rlfj::identify
