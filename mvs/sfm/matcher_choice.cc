#include "mvs/sfm/matcher_choice.h"

#include <cctype>
#include <optional>

#include <fmt/format.h>

#include "engine/core/errors.h"

namespace semrec {
namespace {

struct NumberedName {
  std::string prefix;
  std::string digits;
};

// Splits a stem into the text before its trailing digit run and that run.
std::optional<NumberedName> SplitTrailingNumber(const std::string& stem) {
  std::size_t end = stem.size();
  std::size_t begin = end;
  while (begin > 0 && std::isdigit(static_cast<unsigned char>(stem[begin - 1]))) --begin;
  if (begin == end) return std::nullopt;
  return NumberedName{stem.substr(0, begin), stem.substr(begin)};
}

// Compares digit strings as numbers of any length (leading zeros ignored).
int CompareNumbers(std::string a, std::string b) {
  auto strip = [](std::string& s) {
    const std::size_t nz = s.find_first_not_of('0');
    s = nz == std::string::npos ? std::string() : s.substr(nz);
  };
  strip(a);
  strip(b);
  if (a.size() != b.size()) return a.size() < b.size() ? -1 : 1;
  return a.compare(b) < 0 ? -1 : (a == b ? 0 : 1);
}

}  // namespace

MatcherKind ParseMatcherKind(std::string_view name) {
  if (name == "auto") return MatcherKind::kAuto;
  if (name == "sequential") return MatcherKind::kSequential;
  if (name == "exhaustive") return MatcherKind::kExhaustive;
  throw ValueError(fmt::format("matcher '{}' is not one of auto, sequential, exhaustive", name));
}

std::string_view MatcherKindName(MatcherKind kind) {
  switch (kind) {
    case MatcherKind::kAuto: return "auto";
    case MatcherKind::kSequential: return "sequential";
    case MatcherKind::kExhaustive: return "exhaustive";
  }
  return "auto";
}

bool NamesLookSequential(const std::vector<std::filesystem::path>& images) {
  if (images.size() < 2) return false;
  std::optional<NumberedName> previous;
  for (const std::filesystem::path& image : images) {
    const std::optional<NumberedName> current = SplitTrailingNumber(image.stem().string());
    if (!current) return false;
    if (previous) {
      if (current->prefix != previous->prefix) return false;
      if (CompareNumbers(previous->digits, current->digits) >= 0) return false;
    }
    previous = current;
  }
  return true;
}

MatcherKind ChooseMatcher(const std::vector<std::filesystem::path>& images, MatcherKind requested,
                          int exhaustive_max_images) {
  if (requested != MatcherKind::kAuto) return requested;
  if (static_cast<long long>(images.size()) <= exhaustive_max_images) return MatcherKind::kExhaustive;
  return NamesLookSequential(images) ? MatcherKind::kSequential : MatcherKind::kExhaustive;
}

}  // namespace semrec
