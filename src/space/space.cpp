#include "evogait/space/space.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

namespace evogait {
namespace {

const char* KindName(Encoding::Kind kind) {
  switch (kind) {
    case Encoding::Kind::kReal:
      return "real";
    case Encoding::Kind::kBits:
      return "bits";
    case Encoding::Kind::kSymbols:
      return "symbols";
  }
  return "real";
}

void CheckParameter(const Parameter& p) {
  const std::string who = fmt::format("parameter '{}'", p.name);
  if (p.name.empty()) throw std::invalid_argument("parameter name must not be empty");
  if (!std::isfinite(p.lo) || !std::isfinite(p.hi) || !(p.lo < p.hi)) {
    throw std::invalid_argument(fmt::format(
        "{}: bounds must be finite with lo < hi, got lo {} and hi {}", who, p.lo, p.hi));
  }
  if (!(p.init >= p.lo && p.init <= p.hi)) {
    throw std::invalid_argument(
        fmt::format("{}: init must lie in [{}, {}], got {}", who, p.lo, p.hi, p.init));
  }
  const double safe_lo = p.safe_lo.value_or(p.lo);
  const double safe_hi = p.safe_hi.value_or(p.hi);
  if (!(safe_lo >= p.lo && safe_hi <= p.hi && safe_lo <= safe_hi)) {
    throw std::invalid_argument(
        fmt::format("{}: safe range must lie inside [{}, {}] with safe_lo <= safe_hi, got [{}, {}]",
                    who, p.lo, p.hi, safe_lo, safe_hi));
  }
  switch (p.encoding.kind) {
    case Encoding::Kind::kReal:
      break;
    case Encoding::Kind::kBits:
      if (p.encoding.bits < 1 || p.encoding.bits > 52) {
        throw std::invalid_argument(
            fmt::format("{}: bits must be in [1, 52], got {}", who, p.encoding.bits));
      }
      break;
    case Encoding::Kind::kSymbols: {
      const std::string& a = p.encoding.alphabet;
      if (a.size() < 2 || std::set<char>(a.begin(), a.end()).size() != a.size()) {
        throw std::invalid_argument(
            fmt::format("{}: alphabet must hold at least 2 distinct symbols, got \"{}\"", who, a));
      }
      break;
    }
  }
}

}  // namespace

SearchSpace::SearchSpace(std::vector<Parameter> parameters) : parameters_(std::move(parameters)) {
  std::set<std::string> names;
  for (const Parameter& p : parameters_) {
    CheckParameter(p);
    if (!names.insert(p.name).second) {
      throw std::invalid_argument(fmt::format("parameter name '{}' appears twice", p.name));
    }
  }
}

SearchSpace SearchSpace::Box(int dim, double lo, double hi) {
  if (dim < 1) throw std::invalid_argument(fmt::format("dim must be >= 1, got {}", dim));
  std::vector<Parameter> ps;
  for (int i = 0; i < dim; ++i) {
    Parameter p;
    p.name = fmt::format("x{}", i);
    p.lo = lo;
    p.hi = hi;
    p.init = 0.5 * (lo + hi);
    ps.push_back(p);
  }
  return SearchSpace(std::move(ps));
}

Genome SearchSpace::Initial() const {
  Genome x(dim());
  for (size_t i = 0; i < dim(); ++i) x[i] = parameters_[i].init;
  return x;
}

Genome SearchSpace::Lower() const {
  Genome x(dim());
  for (size_t i = 0; i < dim(); ++i) x[i] = parameters_[i].lo;
  return x;
}

Genome SearchSpace::Upper() const {
  Genome x(dim());
  for (size_t i = 0; i < dim(); ++i) x[i] = parameters_[i].hi;
  return x;
}

Genome SearchSpace::SafeLower() const {
  Genome x(dim());
  for (size_t i = 0; i < dim(); ++i) x[i] = SafeLo(i);
  return x;
}

Genome SearchSpace::SafeUpper() const {
  Genome x(dim());
  for (size_t i = 0; i < dim(); ++i) x[i] = SafeHi(i);
  return x;
}

double SearchSpace::SafeLo(size_t i) const {
  return parameters_[i].safe_lo.value_or(parameters_[i].lo);
}

double SearchSpace::SafeHi(size_t i) const {
  return parameters_[i].safe_hi.value_or(parameters_[i].hi);
}

bool SearchSpace::Contains(const Genome& x) const {
  if (x.size() != dim()) return false;
  for (size_t i = 0; i < dim(); ++i) {
    if (!(x[i] >= parameters_[i].lo && x[i] <= parameters_[i].hi)) return false;
  }
  return true;
}

Genome SearchSpace::Project(Genome x) const {
  if (x.size() != dim()) {
    throw std::invalid_argument(
        fmt::format("genome has {} values, the search space has {}", x.size(), dim()));
  }
  for (size_t i = 0; i < dim(); ++i) {
    const Parameter& p = parameters_[i];
    if (std::isnan(x[i])) {
      x[i] = p.init;
    } else {
      x[i] = std::clamp(x[i], p.lo, p.hi);
    }
  }
  return x;
}

bool SearchSpace::InSafeRange(size_t i, double value) const {
  return value >= SafeLo(i) && value <= SafeHi(i);
}

void SearchSpace::CheckGenome(const Genome& x, const std::string& what) const {
  if (x.size() != dim()) {
    throw std::invalid_argument(
        fmt::format("{} has {} values, the search space has {}", what, x.size(), dim()));
  }
  for (size_t i = 0; i < dim(); ++i) {
    if (!std::isfinite(x[i])) {
      throw std::invalid_argument(
          fmt::format("{}[{}] ({}) must be finite, got {}", what, i, parameters_[i].name, x[i]));
    }
  }
}

SearchSpace SearchSpace::Normalized() const {
  std::vector<Parameter> ps = parameters_;
  for (Parameter& p : ps) {
    const double w = p.hi - p.lo;
    auto unit = [&](double v) { return std::clamp((v - p.lo) / w, 0.0, 1.0); };
    p.init = unit(p.init);
    if (p.safe_lo) p.safe_lo = unit(*p.safe_lo);
    if (p.safe_hi) p.safe_hi = unit(*p.safe_hi);
    p.lo = 0.0;
    p.hi = 1.0;
  }
  return SearchSpace(std::move(ps));
}

Genome SearchSpace::Denormalize(const Genome& unit) const {
  CheckGenome(unit, "normalized genome");
  Genome x(dim());
  for (size_t i = 0; i < dim(); ++i) {
    const Parameter& p = parameters_[i];
    // The end points map exactly, so the top bit code decodes to hi as it does unnormalized.
    x[i] = unit[i] >= 1.0 ? p.hi : p.lo + (p.hi - p.lo) * std::max(0.0, unit[i]);
  }
  return x;
}

Genome SearchSpace::Normalize(const Genome& x) const {
  CheckGenome(x);
  Genome unit(dim());
  for (size_t i = 0; i < dim(); ++i) {
    const Parameter& p = parameters_[i];
    unit[i] = std::clamp((x[i] - p.lo) / (p.hi - p.lo), 0.0, 1.0);
  }
  return unit;
}

SearchSpace SearchSpace::WithDefaultBits(int bits) const {
  std::vector<Parameter> ps = parameters_;
  for (Parameter& p : ps) {
    if (p.encoding.kind != Encoding::Kind::kBits) p.encoding = Encoding::Bits(bits);
  }
  return SearchSpace(std::move(ps));
}

bool SearchSpace::AllBits() const {
  return std::all_of(parameters_.begin(), parameters_.end(),
                     [](const Parameter& p) { return p.encoding.kind == Encoding::Kind::kBits; });
}

nlohmann::json SearchSpace::ToJson() const {
  nlohmann::json out = nlohmann::json::array();
  for (const Parameter& p : parameters_) {
    nlohmann::json j = {{"name", p.name}, {"lo", p.lo}, {"hi", p.hi}, {"init", p.init}};
    if (p.safe_lo) j["safe_lo"] = *p.safe_lo;
    if (p.safe_hi) j["safe_hi"] = *p.safe_hi;
    j["encoding"] = KindName(p.encoding.kind);
    if (p.encoding.kind == Encoding::Kind::kBits) j["bits"] = p.encoding.bits;
    if (p.encoding.kind == Encoding::Kind::kSymbols) j["alphabet"] = p.encoding.alphabet;
    out.push_back(j);
  }
  return out;
}

SearchSpace SearchSpace::FromJson(const nlohmann::json& j) {
  if (!j.is_array()) {
    throw std::invalid_argument("search space must be a JSON array of parameters, got " + j.dump());
  }
  std::vector<Parameter> ps;
  for (const nlohmann::json& e : j) {
    Parameter p;
    p.name = e.at("name").get<std::string>();
    p.lo = e.at("lo").get<double>();
    p.hi = e.at("hi").get<double>();
    p.init = e.value("init", 0.5 * (p.lo + p.hi));
    if (e.contains("safe_lo")) p.safe_lo = e["safe_lo"].get<double>();
    if (e.contains("safe_hi")) p.safe_hi = e["safe_hi"].get<double>();
    const std::string kind = e.value("encoding", "real");
    if (kind == "bits") {
      p.encoding = Encoding::Bits(e.at("bits").get<int>());
    } else if (kind == "symbols") {
      p.encoding = Encoding::Symbols(e.at("alphabet").get<std::string>());
    } else if (kind != "real") {
      throw std::invalid_argument(fmt::format(
          "parameter '{}': encoding must be real, bits or symbols, got '{}'", p.name, kind));
    }
    ps.push_back(std::move(p));
  }
  return SearchSpace(std::move(ps));
}

BitCodec::BitCodec(const SearchSpace& space) {
  for (size_t i = 0; i < space.dim(); ++i) {
    const Parameter& p = space[i];
    if (p.encoding.kind != Encoding::Kind::kBits) {
      throw std::invalid_argument(fmt::format(
          "parameter '{}' is not bit-coded: BitCodec needs bits on every parameter", p.name));
    }
    lo_.push_back(p.lo);
    hi_.push_back(p.hi);
    bits_.push_back(p.encoding.bits);
    offsets_.push_back(total_bits_);
    total_bits_ += static_cast<size_t>(p.encoding.bits);
  }
}

std::vector<uint8_t> BitCodec::Encode(const Genome& x) const {
  if (x.size() != genes()) {
    throw std::invalid_argument(
        fmt::format("genome has {} values, the codec has {} genes", x.size(), genes()));
  }
  std::vector<uint8_t> out(total_bits_);
  for (size_t g = 0; g < genes(); ++g) {
    const double levels = std::ldexp(1.0, bits_[g]) - 1.0;
    const double t = std::clamp((x[g] - lo_[g]) / (hi_[g] - lo_[g]), 0.0, 1.0);
    const uint64_t k = static_cast<uint64_t>(std::llround(t * levels));
    for (int b = 0; b < bits_[g]; ++b) {
      out[offsets_[g] + b] = static_cast<uint8_t>((k >> (bits_[g] - 1 - b)) & 1u);
    }
  }
  return out;
}

uint64_t BitCodec::GeneValue(const std::vector<uint8_t>& bits, size_t gene) const {
  uint64_t k = 0;
  for (int b = 0; b < bits_[gene]; ++b) k = (k << 1) | (bits[offsets_[gene] + b] & 1u);
  return k;
}

Genome BitCodec::Decode(const std::vector<uint8_t>& bits) const {
  if (bits.size() != total_bits_) {
    throw std::invalid_argument(
        fmt::format("bit string has {} bits, the codec needs {}", bits.size(), total_bits_));
  }
  Genome x(genes());
  for (size_t g = 0; g < genes(); ++g) {
    const double levels = std::ldexp(1.0, bits_[g]) - 1.0;
    const double k = static_cast<double>(GeneValue(bits, g));
    // Written so that the top code gives hi exactly and the bottom code lo exactly.
    x[g] = k == levels ? hi_[g] : lo_[g] + (hi_[g] - lo_[g]) * (k / levels);
  }
  return x;
}

SymbolCodec::SymbolCodec(const SearchSpace& space) : space_(space) {
  for (const Parameter& p : space.parameters()) {
    if (p.encoding.kind != Encoding::Kind::kSymbols) {
      throw std::invalid_argument(fmt::format(
          "parameter '{}' is not symbol-coded: SymbolCodec needs an alphabet on every parameter",
          p.name));
    }
  }
}

std::string SymbolCodec::Encode(const Genome& x) const {
  space_.CheckGenome(x);
  std::string out(space_.dim(), ' ');
  for (size_t i = 0; i < space_.dim(); ++i) {
    const Parameter& p = space_[i];
    const double levels = static_cast<double>(p.encoding.alphabet.size() - 1);
    const double t = std::clamp((x[i] - p.lo) / (p.hi - p.lo), 0.0, 1.0);
    out[i] = p.encoding.alphabet[static_cast<size_t>(std::llround(t * levels))];
  }
  return out;
}

Genome SymbolCodec::Decode(const std::string& symbols) const {
  if (symbols.size() != space_.dim()) {
    throw std::invalid_argument(fmt::format("symbol string \"{}\" has {} symbols, expected {}",
                                            symbols, symbols.size(), space_.dim()));
  }
  Genome x(space_.dim());
  for (size_t i = 0; i < space_.dim(); ++i) {
    const Parameter& p = space_[i];
    const size_t k = p.encoding.alphabet.find(symbols[i]);
    if (k == std::string::npos) {
      throw std::invalid_argument(fmt::format("symbol '{}' at position {} ({}) is not in \"{}\"",
                                              symbols[i], i, p.name, p.encoding.alphabet));
    }
    const double levels = static_cast<double>(p.encoding.alphabet.size() - 1);
    x[i] = k + 1 == p.encoding.alphabet.size() ? p.hi : p.lo + (p.hi - p.lo) * (k / levels);
  }
  return x;
}

}  // namespace evogait
