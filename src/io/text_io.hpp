#pragma once
// Private helpers of the io module: reading whole files, splitting lines, parsing numbers with
// errors that name the file, the 1-based line and the field, and printing doubles so that they
// read back exactly. Not installed; only src/io/*.cpp include it.

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace liotrack::io_detail {

/// True for an existing regular file (false, not an exception, when it cannot be checked).
bool is_file(const std::filesystem::path& path);

/// The whole file as bytes; InputError(path, "cannot open file") when it cannot be read.
std::string read_file(const std::filesystem::path& path);

/// Writes `bytes` to `path` (creating nothing else); std::runtime_error naming the path when the
/// file cannot be written.
void write_file(const std::filesystem::path& path, std::string_view bytes);

/// The lines of a text, without their '\n' and a trailing '\r'. A final line without '\n' counts;
/// an empty text has no lines.
std::vector<std::string_view> split_lines(std::string_view text);

/// Tokens separated by spaces or tabs (empty tokens skipped).
std::vector<std::string_view> split_ws(std::string_view line);

/// Tokens separated by `delim`, each trimmed of spaces/tabs; empty tokens are kept.
std::vector<std::string_view> split_on(std::string_view line, char delim);

/// The line trimmed of spaces, tabs and '\r' on both ends.
std::string_view trim(std::string_view s);

/// Where a value comes from, for error messages: "path:line: field 'name': ...".
struct Where {
  const std::string& path;
  std::size_t line = 0;  ///< 1-based; 0 for binary formats
};

/// A double; InputError naming the field unless the token is a number. Non-finite values
/// ("nan", "inf") are an InputError unless `allow_non_finite`.
double parse_double(std::string_view token, const Where& where, std::string_view field,
                    bool allow_non_finite = false);
/// An integer (no fraction, no exponent); InputError naming the field otherwise.
long long parse_int(std::string_view token, const Where& where, std::string_view field);

/// Largest frame index the per-frame text formats accept (label_02, PointRCNN detections): 28 h
/// at 10 Hz. Readers and metrics hold one slot per frame, so a corrupt index (say 2e9) would
/// otherwise ask for gigabytes.
inline constexpr long long kMaxFrameIndex = 1'000'000;
/// A frame index in [0, kMaxFrameIndex]; InputError naming the field otherwise.
int parse_frame_index(std::string_view token, const Where& where, std::string_view field = "frame");

/// Shortest text that reads back to exactly `v` (std::to_chars); "nan"/"inf"/"-inf" as such.
std::string format_double(double v);
/// Fixed notation with `decimals` digits (KITTI style, e.g. "%.6f").
std::string format_fixed(double v, int decimals);

/// Appends format_double(v) for each value, separated by `sep`.
void append_values(std::string& out, const double* v, std::size_t n, char sep = ' ');

}  // namespace liotrack::io_detail
