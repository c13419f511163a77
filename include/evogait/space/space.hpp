#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace evogait {

// A candidate solution in the units of its search space: one real value per parameter.
// Binary and symbol-string optimizers decode to this same form, so every optimizer serves
// every task.
using Genome = std::vector<double>;

// How a discrete optimizer represents one parameter.
struct Encoding {
  enum class Kind { kReal, kBits, kSymbols };
  Kind kind = Kind::kReal;
  // kBits: fixed-point code of this many bits, most significant first (seed 000: 8).
  int bits = 0;
  // kSymbols: the alphabet, in order; symbol k stands for lo + (hi - lo) * k / (size - 1).
  // Seed 001's ASCII genes are "0123456789:;" (codes 48 to 59).
  std::string alphabet;

  static Encoding Real() { return {}; }
  static Encoding Bits(int bits) { return {Kind::kBits, bits, {}}; }
  static Encoding Symbols(std::string alphabet) { return {Kind::kSymbols, 0, std::move(alphabet)}; }
  bool operator==(const Encoding&) const = default;
};

// Seed 001's gene alphabet: ASCII '0' (48) to ';' (59).
inline constexpr const char* kSeed001Alphabet = "0123456789:;";

struct Parameter {
  std::string name;
  double lo = 0.0;
  double hi = 1.0;
  double init = 0.0;
  // Seed 003's safe region: values outside it would harm the robot's joints. Defaults to the
  // whole box when absent.
  std::optional<double> safe_lo;
  std::optional<double> safe_hi;
  Encoding encoding;
  bool operator==(const Parameter&) const = default;
};

// Named, bounded parameters: the box every optimizer searches.
class SearchSpace {
 public:
  SearchSpace() = default;
  // Checks every parameter: lo < hi, init inside [lo, hi], the safe range inside the box,
  // bits in [1, 52], an alphabet of at least 2 distinct symbols, unique non-empty names.
  explicit SearchSpace(std::vector<Parameter> parameters);

  // A box of `dim` real parameters named x0, x1, ... with the same bounds, initial value
  // at the centre.
  static SearchSpace Box(int dim, double lo, double hi);

  size_t dim() const { return parameters_.size(); }
  const Parameter& operator[](size_t i) const { return parameters_[i]; }
  const std::vector<Parameter>& parameters() const { return parameters_; }

  Genome Initial() const;
  Genome Lower() const;
  Genome Upper() const;
  double SafeLo(size_t i) const;
  double SafeHi(size_t i) const;
  // Every parameter's SafeLo / SafeHi.
  Genome SafeLower() const;
  Genome SafeUpper() const;

  // True when x has dim() finite entries, each inside [lo, hi].
  bool Contains(const Genome& x) const;
  // Out-of-bounds points are projected back into the box (seed 002, 3.2: "we forced it back
  // (reproject) into the feasible space"). NaN entries become the parameter's initial value.
  Genome Project(Genome x) const;
  bool InSafeRange(size_t i, double value) const;
  // Throws std::invalid_argument naming the first bad entry, e.g.
  // "genome has 3 values, the search space has 4" or "genome[2] (knee) is nan".
  void CheckGenome(const Genome& x, const std::string& what = "genome") const;

  // The same parameters on [0, 1] each (encodings, names and safe ranges carried over): what
  // the learning loop hands real-valued optimizers, so that sigma0 is in box units whatever
  // the parameters' own units.
  SearchSpace Normalized() const;
  // Maps a point of Normalized() back to this space's units, and the other way.
  Genome Denormalize(const Genome& unit) const;
  Genome Normalize(const Genome& x) const;

  // A copy in which every parameter without a bit encoding gets `bits` bits: how binary
  // optimizers (micro-ga, musga, micro-ais) read a real or symbol-coded space.
  SearchSpace WithDefaultBits(int bits) const;
  // True when every parameter is bit-coded.
  bool AllBits() const;

  nlohmann::json ToJson() const;
  static SearchSpace FromJson(const nlohmann::json& j);

  bool operator==(const SearchSpace&) const = default;

 private:
  std::vector<Parameter> parameters_;
};

// Fixed-point bit strings for a fully bit-coded space (each bit stored in one byte, 0 or 1).
// Gene i occupies bits [offset(i), offset(i) + bits(i)); value k of n bits decodes to
// lo + (hi - lo) * k / (2^n - 1).
class BitCodec {
 public:
  explicit BitCodec(const SearchSpace& space);

  size_t total_bits() const { return total_bits_; }
  size_t genes() const { return offsets_.size(); }
  size_t offset(size_t gene) const { return offsets_[gene]; }
  int bits(size_t gene) const { return bits_[gene]; }

  std::vector<uint8_t> Encode(const Genome& x) const;
  Genome Decode(const std::vector<uint8_t>& bits) const;
  // The unsigned integer held by one gene's bits.
  uint64_t GeneValue(const std::vector<uint8_t>& bits, size_t gene) const;

 private:
  std::vector<double> lo_, hi_;
  std::vector<int> bits_;
  std::vector<size_t> offsets_;
  size_t total_bits_ = 0;
};

// Symbol strings for a fully symbol-coded space: one character per parameter.
class SymbolCodec {
 public:
  explicit SymbolCodec(const SearchSpace& space);

  std::string Encode(const Genome& x) const;
  // Throws std::invalid_argument naming the position and the character when a symbol is not
  // in that parameter's alphabet.
  Genome Decode(const std::string& symbols) const;

 private:
  SearchSpace space_;
};

}  // namespace evogait
