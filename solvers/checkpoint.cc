// Checkpoint file (docs/formats.md, "Solver checkpoints"): little-endian
//   "SEMRECK1" | u32 version (1, or 2 = half-precision xt and p) | u32 kind |
//   u32 num_labels | u32 num_slots | u32 num_blocks | i32 iteration |
//   i32 coords[3 * num_blocks] | f32 x, xbar, xt, p, lam, mu (version 2: xt and p
//   as f16) (sizes follow from the header) | u64 FNV-1a of all before.
#include <bit>
#include <cmath>
#include <cstring>
#include <fstream>

#include <fmt/format.h>

#include "engine/core/atomic_file.h"
#include "engine/core/errors.h"
#include "solvers/labeling_problem.h"
#include "solvers/solver_state.h"

namespace semrec {
namespace {

static_assert(std::endian::native == std::endian::little, "checkpoints assume little endian");
constexpr char kMagic[8] = {'S', 'E', 'M', 'R', 'E', 'C', 'K', '1'};

std::uint64_t Fnv1a(const char* data, size_t n) {
  std::uint64_t h = 1469598103934665603ull;
  for (size_t i = 0; i < n; ++i) h = (h ^ static_cast<unsigned char>(data[i])) * 1099511628211ull;
  return h;
}

struct Sizes {
  size_t x, xbar, xt, p, lam, mu;
};

Sizes ExpectedSizes(SolverKind kind, size_t n, size_t s, size_t blocks) {
  const size_t v = blocks * kBlockVoxels;
  if (kind == SolverKind::kTwoLabel) return {v, v, 0, v * s * 3, 0, 0};
  return {v * n, v * n, v * n * n * 3, v * s * 3, v * n * 3, v * n * 3};
}

template <typename T>
void Put(std::string& out, const T& value) {
  out.append(reinterpret_cast<const char*>(&value), sizeof(T));
}

}  // namespace

std::int64_t SolverState::Bytes() const {
  return static_cast<std::int64_t>(
      sizeof(float) * (x.size() + xbar.size() + xt.size() + p.size() + lam.size() + mu.size()) +
      sizeof(std::uint16_t) * (xt_half.size() + p_half.size()));
}

void WriteCheckpoint(const std::filesystem::path& path, const SolverState& s) {
  const Sizes e = ExpectedSizes(s.kind, s.num_labels, s.num_slots, s.block_coords.size());
  const size_t xt = s.half ? s.xt_half.size() : s.xt.size();
  const size_t p = s.half ? s.p_half.size() : s.p.size();
  SEMREC_CHECK(e.x == s.x.size() && e.xbar == s.xbar.size() && e.xt == xt && e.p == p &&
                   e.lam == s.lam.size() && e.mu == s.mu.size(),
               "solver state sizes disagree with its header");
  std::string out(kMagic, 8);
  Put(out, std::uint32_t{s.half ? 2u : 1u});
  Put(out, static_cast<std::uint32_t>(s.kind));
  Put(out, static_cast<std::uint32_t>(s.num_labels));
  Put(out, static_cast<std::uint32_t>(s.num_slots));
  Put(out, static_cast<std::uint32_t>(s.block_coords.size()));
  Put(out, static_cast<std::int32_t>(s.iteration));
  for (const auto& c : s.block_coords) Put(out, c);
  auto put_array = [&](const auto& a) {
    out.append(reinterpret_cast<const char*>(a.data()), a.size() * sizeof(a[0]));
  };
  put_array(s.x), put_array(s.xbar);
  if (s.half) put_array(s.xt_half), put_array(s.p_half);
  else put_array(s.xt), put_array(s.p);
  put_array(s.lam), put_array(s.mu);
  Put(out, Fnv1a(out.data(), out.size()));
  WriteTextFileAtomically(path, out);
}

SolverState ReadCheckpoint(const std::filesystem::path& path) {
  const std::string in = ReadFileToString(path);
  constexpr size_t kHeader = 8 + 6 * 4;
  if (in.size() < kHeader + 8) throw FormatError(path, fmt::format("checkpoint truncated: {} bytes", in.size()));
  if (std::memcmp(in.data(), kMagic, 8) != 0) throw FormatError(path, "not a semrec solver checkpoint (bad magic)");
  std::uint32_t h[6];
  std::memcpy(h, in.data() + 8, sizeof(h));
  if (h[0] != 1 && h[0] != 2)
    throw FormatError(path, fmt::format("unsupported checkpoint version {}", h[0]));
  if (h[1] > 1) throw FormatError(path, fmt::format("unknown solver kind {}", h[1]));
  if (h[2] < 2 || h[2] > 32) throw FormatError(path, fmt::format("num_labels {} out of [2, 32]", h[2]));
  if (h[3] > 4096) throw FormatError(path, fmt::format("num_slots {} out of range", h[3]));
  const std::int32_t iteration = static_cast<std::int32_t>(h[5]);
  if (iteration < 0) throw FormatError(path, fmt::format("iteration {} is negative", iteration));
  SolverState s;
  s.kind = static_cast<SolverKind>(h[1]);
  s.num_labels = static_cast<int>(h[2]);
  s.num_slots = static_cast<int>(h[3]);
  s.iteration = iteration;
  s.half = h[0] == 2;
  if (s.half && s.kind != SolverKind::kMultiLabel)
    throw FormatError(path, "half-precision checkpoint of the two-label solver");
  const size_t blocks = h[4];
  const Sizes e = ExpectedSizes(s.kind, s.num_labels, s.num_slots, blocks);
  const size_t halves = s.half ? e.xt + e.p : 0;
  const size_t floats = e.x + e.xbar + e.xt + e.p + e.lam + e.mu - halves;
  const size_t expected = kHeader + blocks * 12 + floats * 4 + halves * 2 + 8;
  if (in.size() != expected)
    throw FormatError(path, fmt::format("checkpoint has {} bytes but its header implies {}{}",
                                        in.size(), expected,
                                        in.size() < expected ? " (truncated)" : ""));
  std::uint64_t stored;
  std::memcpy(&stored, in.data() + in.size() - 8, 8);
  if (stored != Fnv1a(in.data(), in.size() - 8))
    throw FormatError(path, "checkpoint checksum mismatch (corrupted file)");
  size_t pos = kHeader;
  s.block_coords.resize(blocks);
  for (auto& c : s.block_coords) {
    std::memcpy(c.data(), in.data() + pos, 12);
    pos += 12;
  }
  auto read_floats = [&](std::vector<float>* vec, size_t n) {
    vec->resize(n);
    if (n > 0) std::memcpy(vec->data(), in.data() + pos, n * 4);  // data() may be null when empty
    pos += n * 4;
    for (size_t k = 0; k < n; ++k)
      if (!std::isfinite((*vec)[k]))
        throw FormatError(path, fmt::format("checkpoint value {} at offset {} is not finite",
                                            (*vec)[k], pos - (n - k) * 4));
  };
  auto read_halves = [&](std::vector<std::uint16_t>* vec, size_t n) {
    vec->resize(n);
    if (n > 0) std::memcpy(vec->data(), in.data() + pos, n * 2);
    pos += n * 2;
    for (size_t k = 0; k < n; ++k)
      if (((*vec)[k] & 0x7c00) == 0x7c00)  // exponent all ones: inf or NaN
        throw FormatError(path, fmt::format("checkpoint half value 0x{:04x} at offset {} is not "
                                            "finite", (*vec)[k], pos - (n - k) * 2));
  };
  read_floats(&s.x, e.x);
  read_floats(&s.xbar, e.xbar);
  if (s.half) read_halves(&s.xt_half, e.xt), read_halves(&s.p_half, e.p);
  else read_floats(&s.xt, e.xt), read_floats(&s.p, e.p);
  read_floats(&s.lam, e.lam);
  read_floats(&s.mu, e.mu);
  return s;
}

}  // namespace semrec
