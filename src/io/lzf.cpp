#include "liotrack/io/lzf.hpp"

#include <stdexcept>

namespace liotrack {

std::string lzf_decompress(std::string_view in, std::size_t out_size) {
  std::string out;
  out.reserve(out_size);
  std::size_t ip = 0;
  const auto byte = [&](std::size_t i) { return static_cast<unsigned>(static_cast<unsigned char>(in[i])); };
  while (ip < in.size()) {
    const unsigned c = byte(ip++);
    if (c < 32) {
      const std::size_t len = c + 1;
      if (ip + len > in.size()) throw std::invalid_argument("lzf: literal run past the end of the input");
      if (out.size() + len > out_size) throw std::invalid_argument("lzf: output larger than expected");
      out.append(in.substr(ip, len));
      ip += len;
      continue;
    }
    std::size_t len = c >> 5;
    if (len == 7) {
      if (ip >= in.size()) throw std::invalid_argument("lzf: truncated back-reference length");
      len += byte(ip++);
    }
    if (ip >= in.size()) throw std::invalid_argument("lzf: truncated back-reference offset");
    const std::size_t offset = ((c & 31u) << 8) + byte(ip++) + 1;
    len += 2;
    if (offset > out.size()) throw std::invalid_argument("lzf: back-reference before the start of the output");
    if (out.size() + len > out_size) throw std::invalid_argument("lzf: output larger than expected");
    std::size_t ref = out.size() - offset;
    for (std::size_t k = 0; k < len; ++k) out.push_back(out[ref++]);  // byte by byte: may overlap
  }
  if (out.size() != out_size) {
    throw std::invalid_argument("lzf: decompressed " + std::to_string(out.size()) + " bytes, expected " +
                                std::to_string(out_size));
  }
  return out;
}

}  // namespace liotrack
