// ReadPly: the three PLY formats (paulbourke.net/dataformats/ply), any vertex layout.
#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>
#include <utility>

#include "ceilsim/core/error.h"
#include "ceilsim/core/io.h"

namespace ceilsim {

namespace {

// The PLY scalar types, each under its two names (the original and the sized one).
enum class Scalar { kInt8, kUint8, kInt16, kUint16, kInt32, kUint32, kFloat32, kFloat64 };

struct ScalarInfo {
  Scalar type;
  const char* name;
  const char* sized_name;
  int bytes;
  bool integral;
  double lo, hi;
};
constexpr ScalarInfo kScalars[] = {
    {Scalar::kInt8, "char", "int8", 1, true, -128.0, 127.0},
    {Scalar::kUint8, "uchar", "uint8", 1, true, 0.0, 255.0},
    {Scalar::kInt16, "short", "int16", 2, true, -32768.0, 32767.0},
    {Scalar::kUint16, "ushort", "uint16", 2, true, 0.0, 65535.0},
    {Scalar::kInt32, "int", "int32", 4, true, -2147483648.0, 2147483647.0},
    {Scalar::kUint32, "uint", "uint32", 4, true, 0.0, 4294967295.0},
    {Scalar::kFloat32, "float", "float32", 4, false, 0.0, 0.0},
    {Scalar::kFloat64, "double", "float64", 8, false, 0.0, 0.0},
};

const ScalarInfo* FindScalar(const std::string& name) {
  for (const ScalarInfo& s : kScalars)
    if (name == s.name || name == s.sized_name) return &s;
  return nullptr;
}

struct Property {
  std::string name;
  const ScalarInfo* value = nullptr;
  const ScalarInfo* list_count = nullptr;  // set for a list property
};

struct Element {
  std::string name;
  uint64_t count = 0;
  std::vector<Property> props;
};

enum class Format { kAscii, kBinaryLittleEndian, kBinaryBigEndian };

// The largest vertex count accepted; beyond it a header is refused before anything is allocated.
constexpr uint64_t kMaxPlyElements = uint64_t(1) << 31;

class PlyParser {
 public:
  PlyParser(std::string path, std::string data) : path_(std::move(path)), data_(std::move(data)) {}

  PointCloud Parse() {
    ParseHeader();
    ++line_;  // the body starts on the line after end_header
    PointCloud cloud;
    for (const Element& e : elements_) {
      if (&e == vertex_)
        ReadVertices(e, cloud);
      else
        SkipElement(e);
    }
    return cloud;
  }

 private:
  [[noreturn]] void Fail(const std::string& what) const { throw InputError(path_ + ": " + what); }
  [[noreturn]] void FailAtLine(const std::string& what) const {
    throw InputError(path_ + ":" + std::to_string(line_) + ": " + what);
  }
  // An error in the data: at its line (ascii) or byte offset (binary).
  [[noreturn]] void FailInData(const std::string& what) const {
    if (format_ == Format::kAscii) FailAtLine(what);
    Fail("byte " + std::to_string(pos_) + ": " + what);
  }

  // A header line without its end of line; false at the end of the data.
  bool NextHeaderLine(std::string& line) {
    if (pos_ >= data_.size()) return false;
    const size_t end = data_.find('\n', pos_);
    const size_t stop = end == std::string::npos ? data_.size() : end;
    line.assign(data_, pos_, stop - pos_);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    pos_ = end == std::string::npos ? data_.size() : end + 1;
    ++line_;
    return true;
  }

  void ParseHeader() {
    std::string line;
    if (!NextHeaderLine(line) || line != "ply") Fail("not a PLY file (first line is not 'ply')");
    bool have_format = false, ended = false;
    while (NextHeaderLine(line)) {
      std::istringstream ls(line);
      std::string word;
      ls >> word;
      if (word.empty() || word == "comment" || word == "obj_info") continue;
      if (word == "end_header") {
        ended = true;
        break;
      }
      if (word == "format") {
        std::string fmt, version;
        ls >> fmt >> version;
        if (fmt == "ascii")
          format_ = Format::kAscii;
        else if (fmt == "binary_little_endian")
          format_ = Format::kBinaryLittleEndian;
        else if (fmt == "binary_big_endian")
          format_ = Format::kBinaryBigEndian;
        else
          FailAtLine("PLY format '" + fmt +
                     "' is not one of ascii, binary_little_endian, binary_big_endian");
        have_format = true;
      } else if (word == "element") {
        Element e;
        std::string count, rest;
        ls >> e.name >> count;
        if (e.name.empty() || count.empty() || (ls >> rest))
          FailAtLine("expected 'element NAME COUNT', got '" + line + "'");
        const auto [end, ec] = std::from_chars(count.data(), count.data() + count.size(), e.count);
        if (ec != std::errc() || end != count.data() + count.size())
          FailAtLine("element '" + e.name + "' count '" + count + "' is not a whole number");
        if (e.count > kMaxPlyElements)
          FailAtLine("element '" + e.name + "' count " + count + " is above the limit of " +
                     std::to_string(kMaxPlyElements));
        for (const Element& other : elements_)
          if (other.name == e.name) FailAtLine("element '" + e.name + "' appears twice");
        elements_.push_back(std::move(e));
      } else if (word == "property") {
        if (elements_.empty()) FailAtLine("property before any element");
        Property p;
        std::string type, rest;
        ls >> type;
        if (type == "list") {
          std::string count_type, value_type;
          ls >> count_type >> value_type;
          p.list_count = FindScalar(count_type);
          if (!p.list_count || !p.list_count->integral)
            FailAtLine("list count type '" + count_type + "' is not an integer type");
          type = value_type;
        }
        p.value = FindScalar(type);
        if (!p.value) FailAtLine("property type '" + type + "' is not supported");
        ls >> p.name;
        if (p.name.empty() || (ls >> rest))
          FailAtLine("expected 'property TYPE NAME', got '" + line + "'");
        Element& e = elements_.back();
        for (const Property& other : e.props)
          if (other.name == p.name)
            FailAtLine("element '" + e.name + "' property '" + p.name + "' appears twice");
        e.props.push_back(std::move(p));
      } else {
        FailAtLine("unknown PLY header line '" + line + "'");
      }
    }
    if (!ended) Fail("PLY header has no end_header line");
    if (!have_format) Fail("PLY header has no format line");
    for (const Element& e : elements_)
      if (e.name == "vertex") vertex_ = &e;
    if (!vertex_) Fail("PLY header has no vertex element");
  }

  // Which value is being read: described only when it is wrong.
  struct Field {
    const Element& e;
    uint64_t index;
    const Property& p;
    bool list_count = false;
    std::string Describe() const {
      return "element '" + e.name + "' " + std::to_string(index) + " property '" + p.name + "'" +
             (list_count ? " (list count)" : "");
    }
  };

  // -- binary --------------------------------------------------------------------------------
  double ReadBinary(const ScalarInfo& s, const Field& f) {
    if (data_.size() - pos_ < size_t(s.bytes)) Fail("PLY data is truncated at " + f.Describe());
    unsigned char b[8];
    std::memcpy(b, data_.data() + pos_, size_t(s.bytes));
    pos_ += size_t(s.bytes);
    if (format_ == Format::kBinaryBigEndian) std::reverse(b, b + s.bytes);
    switch (s.type) {
      case Scalar::kInt8:
        return double(int8_t(b[0]));
      case Scalar::kUint8:
        return double(b[0]);
      case Scalar::kInt16:
        return double(Load<int16_t>(b));
      case Scalar::kUint16:
        return double(Load<uint16_t>(b));
      case Scalar::kInt32:
        return double(Load<int32_t>(b));
      case Scalar::kUint32:
        return double(Load<uint32_t>(b));
      case Scalar::kFloat32:
        return double(Load<float>(b));
      case Scalar::kFloat64:
        return Load<double>(b);
    }
    return 0.0;
  }
  template <typename T>
  static T Load(const unsigned char* b) {
    T v;
    std::memcpy(&v, b, sizeof v);
    return v;
  }

  // -- ascii ---------------------------------------------------------------------------------
  // The next number of the body, one token of at most kMaxToken characters.
  static constexpr size_t kMaxToken = 128;
  double ReadAscii(const ScalarInfo& s, const Field& f) {
    while (pos_ < data_.size() && std::isspace(static_cast<unsigned char>(data_[pos_]))) {
      if (data_[pos_] == '\n') ++line_;
      ++pos_;
    }
    if (pos_ >= data_.size()) Fail("PLY data is truncated at " + f.Describe());
    const size_t start = pos_;
    while (pos_ < data_.size() && !std::isspace(static_cast<unsigned char>(data_[pos_]))) ++pos_;
    const std::string token = data_.substr(start, std::min(pos_ - start, kMaxToken));
    char* end = nullptr;
    const double v = std::strtod(token.c_str(), &end);
    if (pos_ - start > kMaxToken || end != token.c_str() + token.size())
      FailAtLine(f.Describe() + ": '" + token + "' is not a number");
    if (s.integral && !(v == std::floor(v) && v >= s.lo && v <= s.hi))
      FailAtLine(f.Describe() + ": '" + token + "' is not a " + s.name);
    return v;
  }

  double Read(const ScalarInfo& s, const Field& f) {
    return format_ == Format::kAscii ? ReadAscii(s, f) : ReadBinary(s, f);
  }

  // The smallest number of bytes one record of `e` takes: a bound on the count the data holds.
  size_t MinRecordBytes(const Element& e) const {
    size_t n = 0;
    for (const Property& p : e.props)
      n += format_ == Format::kAscii ? 2
                                     : size_t(p.list_count ? p.list_count->bytes : p.value->bytes);
    return n;
  }

  void CheckCountFits(const Element& e) const {
    const size_t min_bytes = MinRecordBytes(e);
    const size_t left = data_.size() - pos_;
    // An ascii record may lack the separator after its last number at the end of the file.
    const size_t slack = format_ == Format::kAscii ? 1 : 0;
    if (min_bytes > 0 && e.count > (left + slack) / min_bytes)
      Fail("PLY data is truncated: element '" + e.name + "' count " + std::to_string(e.count) +
           " needs at least " + std::to_string(min_bytes) + " bytes each, " + std::to_string(left) +
           " bytes are left");
  }

  void SkipElement(const Element& e) {
    if (e.props.empty()) return;  // nothing stored, whatever the count
    CheckCountFits(e);
    bool fixed = format_ != Format::kAscii;
    for (const Property& p : e.props) fixed = fixed && !p.list_count;
    if (fixed) {  // CheckCountFits proved the bytes are there
      pos_ += size_t(e.count) * MinRecordBytes(e);
      return;
    }
    for (uint64_t i = 0; i < e.count; ++i)
      for (const Property& p : e.props) SkipProperty(e, i, p);
  }

  void SkipProperty(const Element& e, uint64_t i, const Property& p) {
    if (!p.list_count) {
      Read(*p.value, Field{e, i, p});
      return;
    }
    const double n = Read(*p.list_count, Field{e, i, p, true});
    if (n < 0)
      FailInData(Field{e, i, p, true}.Describe() + ": " + std::to_string(int64_t(n)) +
                 " is negative");
    if (format_ != Format::kAscii) {
      const size_t bytes = size_t(n) * size_t(p.value->bytes);
      if (data_.size() - pos_ < bytes)
        Fail("PLY data is truncated at " + Field{e, i, p}.Describe());
      pos_ += bytes;
      return;
    }
    for (uint64_t k = 0; k < uint64_t(n); ++k) Read(*p.value, Field{e, i, p});
  }

  int Find(const Element& e, const char* name, const char* alias = nullptr) const {
    for (size_t k = 0; k < e.props.size(); ++k)
      if (e.props[k].name == name || (alias && e.props[k].name == alias)) {
        if (e.props[k].list_count)
          Fail("PLY vertex property '" + e.props[k].name + "' is a list, not a number");
        return int(k);
      }
    return -1;
  }

  void ReadVertices(const Element& e, PointCloud& cloud) {
    const int x = Find(e, "x"), y = Find(e, "y"), z = Find(e, "z");
    for (auto [k, name] : {std::pair{x, "x"}, {y, "y"}, {z, "z"}})
      if (k < 0) Fail(std::string("PLY vertex element lacks property '") + name + "'");
    const int nx = Find(e, "nx", "normal_x"), ny = Find(e, "ny", "normal_y"),
              nz = Find(e, "nz", "normal_z");
    const int nn = (nx >= 0) + (ny >= 0) + (nz >= 0);
    if (nn != 0 && nn != 3) Fail("PLY vertex element has some but not all of nx, ny, nz");
    const int count = Find(e, "count");
    CheckCountFits(e);
    // CheckCountFits bounds the count by the bytes left, so these allocations are too.
    cloud.points.reserve(size_t(e.count));
    if (nn == 3) cloud.normals.reserve(size_t(e.count));
    if (count >= 0) cloud.counts.reserve(size_t(e.count));
    std::vector<double> v(e.props.size(), 0.0);
    for (uint64_t i = 0; i < e.count; ++i) {
      for (size_t k = 0; k < e.props.size(); ++k) {
        const Property& p = e.props[k];
        if (p.list_count)
          SkipProperty(e, i, p);
        else
          v[k] = Read(*p.value, Field{e, i, p});
      }
      cloud.points.emplace_back(v[size_t(x)], v[size_t(y)], v[size_t(z)]);
      if (nn == 3) cloud.normals.emplace_back(v[size_t(nx)], v[size_t(ny)], v[size_t(nz)]);
      if (count >= 0) {
        const double c = v[size_t(count)];
        if (!(c >= 0 && c <= 4294967295.0 && c == std::floor(c)))
          FailInData(Field{e, i, e.props[size_t(count)]}.Describe() + ": " + std::to_string(c) +
                     " is not a whole number from 0 to 4294967295");
        cloud.counts.push_back(uint32_t(c));
      }
    }
  }

  std::string path_;
  std::string data_;
  size_t pos_ = 0;
  int line_ = 0;  // the line last read (header and ascii body)
  Format format_ = Format::kAscii;
  std::vector<Element> elements_;
  const Element* vertex_ = nullptr;
};

}  // namespace

PointCloud ReadPly(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open");
  std::string data;
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  in.seekg(0, std::ios::beg);
  if (size > 0 && in) {  // a regular file: one read
    data.resize(size_t(size));
    in.read(data.data(), std::streamsize(size));
    data.resize(size_t(in.gcount()));
  } else {  // not seekable: whatever the stream gives
    in.clear();
    data.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  if (in.bad()) throw InputError(path + ": read failed");
  return PlyParser(path, std::move(data)).Parse();
}

}  // namespace ceilsim
