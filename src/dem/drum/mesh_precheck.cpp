#include "sagmill/dem/drum/mesh_precheck.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cstring>
#include <limits>
#include <streambuf>
#include <vector>

#include "sagmill/io/error.hpp"

namespace sagmill::dem {

namespace {

using u64 = std::uint64_t;

std::string str(u64 v) {
  return std::to_string(v);
}

// How to raise the limit, for the messages of counts over max_triangles.
std::string raise_hint(const MeshLimits& limits) {
  return " ([drum.mesh] max_triangles = " + str(limits.max_triangles) + "; raise it, up to " +
         str(MeshLimits::kMaxTrianglesCeiling) + ", to accept a larger mesh)";
}

// Reads the bytes once, front to back, through a 64 KiB window.
class Reader {
 public:
  Reader(std::istream& in, u64 total, std::string_view source)
      : in_(in), total_(total), source_(source), buf_(std::size_t{1} << 16) {}

  int get() {
    if (at_ == end_ && !fill()) return -1;
    ++pos_;
    return static_cast<unsigned char>(buf_[at_++]);
  }
  int peek() {
    if (at_ == end_ && !fill()) return -1;
    return static_cast<unsigned char>(buf_[at_]);
  }
  u64 pos() const { return pos_; }
  u64 remaining() const { return total_ - pos_; }
  /// Exactly n bytes into out, or false at the end.
  bool read(char* out, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) {
      const int c = get();
      if (c < 0) return false;
      out[i] = static_cast<char>(c);
    }
    return true;
  }
  bool skip(u64 n) {
    if (n > remaining()) return false;
    while (n > 0) {
      if (at_ == end_ && !fill()) return false;
      const u64 step = std::min<u64>(n, end_ - at_);
      at_ += static_cast<std::size_t>(step);
      pos_ += step;
      n -= step;
    }
    return true;
  }

 private:
  bool fill() {
    if (consumed_ >= total_) return false;
    const u64 want = std::min<u64>(buf_.size(), total_ - consumed_);
    in_.read(buf_.data(), static_cast<std::streamsize>(want));
    const auto got = static_cast<u64>(in_.gcount());
    if (got != want) {
      throw InputError(source_ + ": could read only " + str(consumed_ + got) + " of its " +
                       str(total_) + " bytes (did the file change while it was read?)");
    }
    consumed_ += got;
    at_ = 0;
    end_ = static_cast<std::size_t>(got);
    return true;
  }

  std::istream& in_;
  u64 total_;
  std::string source_;
  std::vector<char> buf_;
  std::size_t at_ = 0, end_ = 0;
  u64 consumed_ = 0, pos_ = 0;
};

// A read-only streambuf over bytes in memory.
class ViewBuf : public std::streambuf {
 public:
  explicit ViewBuf(std::string_view s) {
    char* p = const_cast<char*>(s.data());  // never written: the buffer is only read
    setg(p, p, p + s.size());
  }
};

void check_text_size(u64 bytes, const std::string& flavour, const MeshImportOptions& o,
                     const std::string& src) {
  const u64 allowed = kMeshFileFixedBytes + kMeshFileBytesPerTriangle * o.limits.max_triangles;
  if (bytes > allowed) {
    throw InputError(src + ": the " + flavour + " file has " + str(bytes) +
                     " bytes, more than the " + str(allowed) + " allowed for " +
                     str(o.limits.max_triangles) + " triangles (1 MiB + 1 KiB per triangle)" +
                     raise_hint(o.limits));
  }
}

void check_triangles(u64 n, const std::string& what, const MeshImportOptions& o,
                     const std::string& src) {
  if (n > o.limits.max_triangles) {
    throw InputError(src + ": " + what + " " + str(n) + " triangles, more than the limit of " +
                     str(o.limits.max_triangles) + raise_hint(o.limits));
  }
}

void check_vertices(u64 n, const std::string& what, const MeshImportOptions& o,
                    const std::string& src) {
  const u64 allowed = kMeshVerticesPerTriangle * o.limits.max_triangles;
  if (n > allowed) {
    throw InputError(src + ": " + what + " " + str(n) + " vertices, more than the " + str(allowed) +
                     " (3 per triangle) allowed for " + str(o.limits.max_triangles) + " triangles" +
                     raise_hint(o.limits));
  }
}

// The byte `c` of a text region (OBJ, a PLY header or ASCII PLY body) at line `line`:
// assimp 5.2's line reader (IOStreamBuffer::getNextLine, getNextDataLine) takes NUL, form
// feed and CR for line ends and then scans for the next LF without a bound, past its buffer
// when there is none; so these are refused, and a CR must come before an LF.
void check_text_byte(int c, Reader& r, u64 line, const std::string& flavour,
                     const std::string& src) {
  if (c == 0 || c == '\f') {
    throw InputError(src + ": " + flavour + " line " + str(line) + " holds a " +
                     (c == 0 ? "NUL byte" : "form feed") +
                     ", which a text mesh file never has (refused: assimp 5.2 misreads it)");
  }
  if (c == '\r' && r.peek() != '\n') {
    throw InputError(src + ": " + flavour + " line " + str(line) +
                     " ends with a carriage return not followed by a line feed (only LF and "
                     "CRLF line ends are read: assimp 5.2 misreads the others)");
  }
}

// --- STL ---

bool ply_real(const std::string& t);

MeshInputSurvey check_stl(Reader& r, u64 bytes, const MeshImportOptions& o,
                          const std::string& src) {
  std::array<char, 84> head{};
  const std::size_t n = static_cast<std::size_t>(std::min<u64>(84, bytes));
  if (!r.read(head.data(), n)) throw InputError(src + ": short read");
  std::uint32_t count = 0;
  if (n == 84) {
    for (int i = 3; i >= 0; --i)
      count = (count << 8) | static_cast<unsigned char>(head[80 + i]);
    // assimp 5.2 takes a file for binary when its size equals 84 + 50 × count in 32-bit
    // arithmetic (which wraps); such a file must match exactly.
    const std::uint32_t wrapped = 84u + 50u * count;
    const u64 needed = 84 + 50 * u64{count};
    if (wrapped == bytes) {
      if (needed != bytes) {
        throw InputError(src + ": the binary STL header says " + str(count) +
                         " triangles, which take 84 + 50 × " + str(count) + " = " + str(needed) +
                         " bytes, but the file has " + str(bytes) + " bytes");
      }
      if (count == 0) throw InputError(src + ": the binary STL header says 0 triangles");
      check_triangles(count, "the binary STL header says", o, src);
      return {MeshInputFormat::stl, "binary STL", bytes, count, 3 * u64{count}};
    }
  }
  const bool solid = n > 5 && std::memcmp(head.data(), "solid", 5) == 0;
  if (!solid) {
    if (n > 0 && (head[0] == ' ' || head[0] == '\t')) {
      std::size_t i = 0;
      while (i < n && (head[i] == ' ' || head[i] == '\t'))
        ++i;
      if (n - i >= 5 && std::memcmp(head.data() + i, "solid", 5) == 0) {
        throw InputError(src +
                         ": the ASCII STL has blanks before 'solid'; start the file with it "
                         "(assimp 5.2's test for ASCII reads past the end of a short file "
                         "indented so)");
      }
    }
    if (n < 84) {
      throw InputError(src + ": the file has " + str(bytes) +
                       " bytes: too short for a binary STL (84 bytes at least) and not an "
                       "ASCII STL (which starts with 'solid')");
    }
    throw InputError(src + ": not an STL file: as a binary STL, its header says " + str(count) +
                     " triangles, which take 84 + 50 × " + str(count) + " = " +
                     str(84 + 50 * u64{count}) + " bytes, but the file has " + str(bytes) +
                     " bytes; and it does not start with 'solid' as an ASCII STL does");
  }
  check_text_size(bytes, "ASCII STL", o, src);
  // The grammar of an ASCII STL, strictly: assimp 5.2's reader leaks the mesh it was
  // building on every error it throws (a facet of two vertices, a name of 1024 bytes, an
  // end inside a facet: found by fuzz_mesh), so only files it reads without one pass.
  std::size_t hi = 0;  // the next byte of `head` still to tokenize
  u64 lineno = 1;
  bool newline_before = false;  // a line end since the previous token
  auto next_byte = [&]() -> int {
    if (hi < n) return static_cast<unsigned char>(head[hi++]);
    return r.get();
  };
  int pending = -2;  // a byte read ahead
  auto get = [&]() -> int {
    const int c = pending != -2 ? pending : next_byte();
    pending = -2;
    return c;
  };
  auto blank = [](int c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; };
  // An error in the grammar; a file of 84 bytes or more may be a binary STL whose header
  // starts with "solid" (some exporters write one) and whose count is wrong.
  const bool binary_bytes = n == 84 && std::any_of(head.begin(), head.end(), [](char ch) {
                              const auto u = static_cast<unsigned char>(ch);
                              return (u < 0x20 && u != '\t' && u != '\r' && u != '\n') || u >= 0x7f;
                            });
  auto fail = [&](const std::string& what) {
    std::string m = src + ": ASCII STL line " + str(lineno) + ": " + what;
    if (binary_bytes) {
      m += "; as a binary STL (whose header may start with 'solid' too) its header says " +
           str(count) + " triangles, which take " + str(84 + 50 * u64{count}) +
           " bytes, but the file has " + str(bytes) + " bytes";
    }
    throw InputError(m);
  };
  auto token = [&]() {
    std::string t;
    newline_before = false;
    int c = get();
    for (; blank(c); c = get()) {
      if (c == '\n') ++lineno;
      if (c == '\n' || c == '\r') newline_before = true;
    }
    for (; c >= 0 && !blank(c); c = get()) {
      if (c < 0x20 || c == 0x7f)
        fail("a control character (byte " + str(static_cast<u64>(c)) + ")");
      t.push_back(static_cast<char>(c));
      if (t.size() > 1000) {
        fail("a word longer than 1000 bytes (assimp 5.2 refuses names of 1024 and leaks on it)");
      }
    }
    pending = c;
    return t;
  };
  auto rest_of_line = [&] {  // a solid's name: words up to the line end
    for (;;) {
      const std::string t = token();
      if (t.empty()) return std::string();
      if (newline_before) return t;
      if (t == "facet" || t == "vertex" || t == "endsolid" || t == "solid" || t == "endfacet" ||
          t == "outer" || t == "loop" || t == "endloop" || t == "normal") {
        fail("a solid's name holds '" + t + "'");
      }
    }
  };
  auto expect = [&](const std::string& t, const char* want) {
    if (t != want) fail(std::string("expected '") + want + "', found '" + t.substr(0, 40) + "'");
  };
  // assimp 5.2 reads a facet's normal and a vertex's coordinates with blanks but no line
  // end between them (SkipSpaces): a line end there drops the normal or throws, and it
  // leaks on either (found by fuzz_mesh), so they must be on the line of their keyword.
  auto on_the_line = [&](const std::string& t, const char* after) {
    if (newline_before)
      fail("a line end inside '" + std::string(after) + "' before '" + t.substr(0, 40) + "'");
  };
  auto number = [&](const char* after) {
    const std::string t = token();
    on_the_line(t, after);
    if (!ply_real(t)) fail("'" + t.substr(0, 40) + "' is not a number");
  };
  u64 facets = 0, solids = 0;
  std::string t = token();
  while (!t.empty()) {
    expect(t, "solid");
    if (++solids > kMeshMaxParts) {
      throw InputError(src + ": the ASCII STL has more than " + str(kMeshMaxParts) +
                       " solids (assimp makes a mesh of each): merge them");
    }
    t = rest_of_line();
    while (t == "facet") {
      t = token();
      on_the_line(t, "facet normal");
      expect(t, "normal");
      number("facet normal"), number("facet normal"), number("facet normal");
      expect(token(), "outer");
      expect(token(), "loop");
      for (int k = 0; k < 3; ++k) {
        expect(token(), "vertex");
        number("vertex"), number("vertex"), number("vertex");
      }
      expect(token(), "endloop");
      expect(token(), "endfacet");
      check_triangles(++facets, "the ASCII STL has, by line " + str(lineno) + ",", o, src);
      t = token();
    }
    if (t.empty()) break;  // assimp reads a missing endsolid as the end
    expect(t, "endsolid");
    t = rest_of_line();
  }
  if (facets == 0) fail("the ASCII STL has no facets");
  return {MeshInputFormat::stl, "ASCII STL", bytes, facets, 3 * facets};
}

// --- OBJ ---

std::vector<std::string> split_blanks(const std::string& line);

bool obj_blank(char c) {
  return c == ' ' || c == '\t';
}

// The vertices assimp 5.2's ObjFileParser::getFace stores for a face line: its loop steps
// through the line by the digit count of each atoi() value, so that "0001" yields four
// vertices and "1-2" two; emulated exactly (the counts bound the triangles).
// Also checks each vertex index against the vertices ('v' lines) there are: assimp 5.2's
// ObjFileImporter throws on one out of range after it has built the meshes before it,
// which it then leaks (found by fuzz_mesh); `max_index` gets the largest 1-based index.
u64 obj_face_vertices(const std::string& line, u64 lineno, const std::string& src,
                      u64 vertices_so_far, u64& max_index) {
  const std::size_t n = line.size();
  std::size_t i = 0;
  while (i < n && !obj_blank(line[i]))
    ++i;  // the keyword
  while (i < n && obj_blank(line[i]))
    ++i;
  u64 k = 0;
  int ipos = 0;
  while (i < n) {
    std::size_t step = 1;
    const char c = line[i];
    if (c == '/') {
      ++ipos;
    } else if (obj_blank(c)) {
      ipos = 0;
    } else {
      std::size_t j = i;
      bool negative = false;
      if (line[j] == '+' || line[j] == '-') negative = line[j++] == '-';
      long long value = 0;
      while (j < n && line[j] >= '0' && line[j] <= '9') {
        value = value * 10 + (line[j] - '0');
        if (value > 2147483648LL) {
          throw InputError(src + ": OBJ line " + str(lineno) +
                           ": a face index beyond 2^31 (assimp 5.2's face parser steps past "
                           "the line on it)");
        }
        ++j;
      }
      if (negative) value = -value;
      if (value > std::numeric_limits<int>::max()) {
        throw InputError(src + ": OBJ line " + str(lineno) + ": a face index beyond 2^31 - 1");
      }
      const int ival = static_cast<int>(value);
      if (ival == 0) {  // assimp throws "Invalid face index" (OBJ counts from 1)
        throw InputError(src + ": OBJ line " + str(lineno) +
                         ": a face index that is 0 or not a number (OBJ counts vertices from 1)");
      }
      if (ival < 0) ++step;
      for (int t = ival / 10; t != 0; t /= 10)
        ++step;
      if (ipos == 0) {
        ++k;
        if (ival > 0) {
          max_index = std::max<u64>(max_index, static_cast<u64>(ival));
        } else if (static_cast<long long>(vertices_so_far) + ival < 0) {
          throw InputError(src + ": OBJ line " + str(lineno) + " refers to vertex " +
                           std::to_string(ival) + " (counted back), but only " +
                           str(vertices_so_far) + " vertices come before it");
        }
      }
    }
    i += step;
  }
  return k;
}

// A number as an OBJ vertex line holds it: assimp 5.2 counts a vertex's components by
// their first character (a digit or sign), so ".5" would not count.
bool obj_real(const std::string& t) {
  return !t.empty() &&
         (std::isdigit(static_cast<unsigned char>(t[0])) || t[0] == '-' || t[0] == '+') &&
         ply_real(t);
}

MeshInputSurvey check_obj(Reader& r, u64 bytes, const MeshImportOptions& o,
                          const std::string& src) {
  check_text_size(bytes, "OBJ", o, src);
  u64 vertices = 0, triangles = 0, parts = 0, lineno = 1, max_index = 0;
  std::string line;
  auto process = [&] {
    if (!line.empty() && (line[0] == 'o' || line[0] == 'g' || line[0] == 'u' || line[0] == 'm') &&
        ++parts > kMeshMaxParts) {
      throw InputError(src + ": the OBJ has more than " + str(kMeshMaxParts) +
                       " o, g, usemtl and mtllib lines (by line " + str(lineno) +
                       "; assimp makes an object or mesh of each): merge the parts");
    }
    if (line.size() >= 2 && line[0] == 'v' && obj_blank(line[1])) {
      // Exactly what assimp stores as a vertex (3, 4 or 6 numbers), so that the count is
      // its count; it drops other 'v' lines silently.
      const auto t = split_blanks(line);
      const bool numbers = std::all_of(t.begin() + 1, t.end(), obj_real);
      if (!numbers || (t.size() != 4 && t.size() != 5 && t.size() != 7)) {
        throw InputError(src + ": OBJ line " + str(lineno) +
                         ": a vertex is 'v x y z' (or x y z w, or x y z r g b) in decimal "
                         "numbers");
      }
      check_vertices(++vertices, "the OBJ has, by line " + str(lineno) + ",", o, src);
    } else if (!line.empty() && (line[0] == 'f' || line[0] == 'l' || line[0] == 'p')) {
      const u64 k = obj_face_vertices(line, lineno, src, vertices, max_index);
      if (line[0] == 'f' && k >= 3) triangles += k - 2;  // a k-gon makes k − 2 triangles
      check_triangles(triangles, "the OBJ's face lines up to line " + str(lineno) + " make", o,
                      src);
    }
    line.clear();
  };
  for (int c = r.get(); c >= 0; c = r.get()) {
    check_text_byte(c, r, lineno, "OBJ", src);
    if (c == '\n' || c == '\r') {
      process();
      if (c == '\n') ++lineno;
      continue;
    }
    if (c == '\\') {
      const int next = r.peek();
      if (next == '\n' || next == '\r' || next < 0) {
        throw InputError(src + ": OBJ line " + str(lineno) +
                         " ends with a backslash (a line continuation): join the lines "
                         "(assimp 5.2 can read past its buffer on a continuation)");
      }
    }
    line.push_back(static_cast<char>(c));
    if (line.size() > kObjMaxLineBytes) {
      throw InputError(src + ": OBJ line " + str(lineno) + " is longer than " +
                       str(kObjMaxLineBytes) + " bytes");
    }
  }
  process();
  if (max_index > vertices) {
    throw InputError(src + ": the OBJ's faces refer to vertex " + str(max_index) + ", but it has " +
                     str(vertices) + " vertices");
  }
  return {MeshInputFormat::obj, "OBJ", bytes, triangles, vertices};
}

// --- PLY ---

struct PlyType {
  const char* name;
  int bytes;
  bool integer;
  bool is_signed;
};

// The type names assimp 5.2's PLY parser knows (PLY::Property::ParseDataType).
const PlyType* ply_type(const std::string& name) {
  static const PlyType types[] = {
      {"char", 1, true, true},     {"int8", 1, true, true},      {"uchar", 1, true, false},
      {"uint8", 1, true, false},   {"short", 2, true, true},     {"int16", 2, true, true},
      {"ushort", 2, true, false},  {"uint16", 2, true, false},   {"int", 4, true, true},
      {"int32", 4, true, true},    {"uint", 4, true, false},     {"uint32", 4, true, false},
      {"float", 4, false, true},   {"float32", 4, false, true},  {"double", 8, false, true},
      {"float64", 8, false, true}, {"double64", 8, false, true},
  };
  for (const PlyType& t : types) {
    if (name == t.name) return &t;
  }
  return nullptr;
}

struct PlyProperty {
  const PlyType* type = nullptr;
  const PlyType* count_type = nullptr;  // a list's count, or null
  bool vertex_indices = false;          // the list assimp makes faces of
};

struct PlyElement {
  std::string name;
  u64 count = 0;
  std::vector<PlyProperty> properties;
  bool faces() const { return name == "face"; }
  u64 fixed_bytes() const {  // the least one binary instance takes
    u64 b = 0;
    for (const PlyProperty& p : properties)
      b += static_cast<u64>(p.count_type ? p.count_type->bytes : p.type->bytes);
    return b;
  }
};

std::vector<std::string> split_blanks(const std::string& line) {
  std::vector<std::string> out;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && obj_blank(line[i]))
      ++i;
    const std::size_t start = i;
    while (i < line.size() && !obj_blank(line[i]))
      ++i;
    if (i > start) out.push_back(line.substr(start, i - start));
  }
  return out;
}

// A decimal integer without sign or with '-' (signed types), within the type's range.
bool ply_integer(const std::string& t, const PlyType& type, long long& value) {
  std::size_t i = 0;
  const bool negative = !t.empty() && t[0] == '-';
  if (negative) {
    if (!type.is_signed) return false;
    i = 1;
  }
  if (i == t.size() || t.size() - i > 10) return false;
  long long v = 0;
  for (; i < t.size(); ++i) {
    if (t[i] < '0' || t[i] > '9') return false;
    v = v * 10 + (t[i] - '0');
  }
  v = negative ? -v : v;
  const int bits = 8 * type.bytes;
  const long long hi = type.is_signed ? (1LL << (bits - 1)) - 1 : (1LL << bits) - 1;
  const long long lo = type.is_signed ? -(1LL << (bits - 1)) : 0;
  value = v;
  return v >= lo && v <= hi;
}

// [sign] digits [. digits] [e [sign] digits], or with the digits after the point only.
bool ply_real(const std::string& t) {
  std::size_t i = 0;
  auto digits = [&] {
    const std::size_t s = i;
    while (i < t.size() && t[i] >= '0' && t[i] <= '9')
      ++i;
    return i - s;
  };
  if (i < t.size() && (t[i] == '+' || t[i] == '-')) ++i;
  std::size_t d = digits();
  if (i < t.size() && t[i] == '.') {
    ++i;
    d += digits();
  }
  if (d == 0) return false;
  if (i < t.size() && (t[i] == 'e' || t[i] == 'E')) {
    ++i;
    if (i < t.size() && (t[i] == '+' || t[i] == '-')) ++i;
    if (digits() == 0) return false;
  }
  return i == t.size();
}

MeshInputSurvey check_ply(Reader& r, u64 bytes, const MeshImportOptions& o,
                          const std::string& src) {
  check_text_size(bytes, "PLY", o, src);
  u64 lineno = 0;
  bool binary = false, big_endian = false;
  // One line of the header or an ASCII body: false at the end of the file.
  auto next_line = [&](std::string& line, const char* flavour) {
    line.clear();
    int c = r.get();
    if (c < 0) return false;
    ++lineno;
    for (; c >= 0 && c != '\n'; c = r.get()) {
      check_text_byte(c, r, lineno, flavour, src);
      if (c == '\r') {
        if (binary) {
          throw InputError(src + ": binary PLY header line " + str(lineno) +
                           " ends with CR LF: use LF (the binary data would be misaligned)");
        }
        continue;
      }
      line.push_back(static_cast<char>(c));
      if (line.size() > kObjMaxLineBytes) {
        throw InputError(src + ": PLY line " + str(lineno) + " is longer than " +
                         str(kObjMaxLineBytes) + " bytes");
      }
    }
    return true;
  };
  auto refuse = [&](const std::string& what) {
    throw InputError(src + ": PLY line " + str(lineno) + ": " + what);
  };

  std::string line;
  if (!next_line(line, "PLY") || (split_blanks(line) != std::vector<std::string>{"ply"} &&
                                  split_blanks(line) != std::vector<std::string>{"PLY"})) {
    refuse("the file must start with a line 'ply'");
  }
  if (!next_line(line, "PLY")) refuse("no format line");
  {
    const auto t = split_blanks(line);
    if (t.size() != 3 || t[0] != "format" ||
        (t[1] != "ascii" && t[1] != "binary_little_endian" && t[1] != "binary_big_endian")) {
      refuse("the second line must be 'format ascii|binary_little_endian|binary_big_endian 1.0'");
    }
    binary = t[1] != "ascii";
    big_endian = t[1] == "binary_big_endian";
  }
  const char* flavour = binary ? "binary PLY" : "ASCII PLY";
  std::vector<PlyElement> elements;
  for (;;) {
    if (!next_line(line, "PLY")) refuse("the header has no 'end_header' line");
    const auto t = split_blanks(line);
    if (t.empty()) refuse("an empty header line");
    if (t[0] == "comment" || t[0] == "obj_info") {
      // assimp 5.2 ends an element's property list at a comment; only before elements.
      if (!elements.empty()) refuse("comment and obj_info lines are read before the elements only");
    } else if (t[0] == "element") {
      if (t.size() != 3) refuse("expected 'element NAME COUNT'");
      if (!elements.empty() && elements.back().properties.empty()) {
        refuse("element '" + elements.back().name + "' has no properties");
      }
      if (t[1] == "tristrips") {
        // Found by fuzz_mesh: assimp 5.2.5 writes every triangle of a strip into the same
        // face (PlyLoader::LoadFace), keeping the last and leaking the others — a wrong mesh
        // without an error (fixed upstream after 5.2.5, assimp commit 929bff183).
        refuse(
            "triangle strips (element tristrips) are not read: assimp 5.2 keeps one "
            "triangle of each strip; write the triangles as faces");
      }
      PlyElement e;
      e.name = t[1];
      long long count = 0;
      static const PlyType kCount{"uint", 4, true, false};
      if (!ply_integer(t[2], kCount, count)) {
        refuse("the count of element '" + t[1] + "' is not a number of 0 to 4294967295");
      }
      e.count = static_cast<u64>(count);
      elements.push_back(std::move(e));
    } else if (t[0] == "property") {
      if (elements.empty()) refuse("a property before any element");
      PlyProperty p;
      const std::string* name = nullptr;
      if (t.size() == 5 && t[1] == "list") {
        p.count_type = ply_type(t[2]);
        p.type = ply_type(t[3]);
        if (!p.count_type || !p.count_type->integer) {
          refuse("a list's count type must be an integer type, not '" + t[2] + "'");
        }
        name = &t[4];
      } else if (t.size() == 3) {
        p.type = ply_type(t[1]);
        name = &t[2];
      } else {
        refuse("expected 'property TYPE NAME' or 'property list COUNT_TYPE TYPE NAME'");
      }
      if (!p.type) refuse("unknown property type in '" + line + "'");
      p.vertex_indices = p.count_type && (*name == "vertex_indices" || *name == "vertex_index");
      elements.back().properties.push_back(p);
    } else if (t[0] == "end_header" && t.size() == 1) {
      break;
    } else {
      refuse("not a header line sagmill reads: '" + line.substr(0, 80) + "'");
    }
  }
  if (elements.empty()) refuse("the header declares no elements");
  if (elements.back().properties.empty()) {
    refuse("element '" + elements.back().name + "' has no properties");
  }

  // The header's counts, before the body: against the limits and the bytes left.
  u64 vertices = 0, faces = 0, least = 0;
  for (const PlyElement& e : elements) {
    if (e.name == "vertex") vertices += e.count;
    if (e.faces()) faces += e.count;
    least += e.count * (binary ? e.fixed_bytes() : 1);
    if (least > r.remaining()) break;  // (and no overflow)
  }
  check_vertices(vertices, "the PLY header says", o, src);
  if (faces > o.limits.max_triangles) {
    throw InputError(src + ": the PLY header says " + str(faces) +
                     " faces, more than the limit of " + str(o.limits.max_triangles) +
                     " triangles" + raise_hint(o.limits));
  }
  if (least > r.remaining()) {
    throw InputError(src + ": the PLY header's element counts need at least " + str(least) +
                     " bytes of data, but the file has " + str(r.remaining()) +
                     " after the header");
  }

  // The body: every list count against the data there is (assimp 5.2 allocates a list
  // of the count it reads before reading it), and the triangles the faces make.
  u64 triangles = 0;
  auto add_face = [&](u64 k, const std::string& where) {
    if (k < 3) {
      // Found by fuzz_mesh: an empty face makes assimp 5.2's TriangulateProcess fail its
      // assertion (numOut != mNumFaces) and abort the process; a drum has none of 1 or 2.
      throw InputError(src + ": PLY " + where + " has " + str(k) +
                       " vertex indices; a face needs at least 3");
    }
    triangles += k - 2;
    check_triangles(triangles, "the PLY's faces make at least", o, src);
  };
  if (binary) {
    auto read_count = [&](const PlyType& type, const std::string& e, u64 i) {
      unsigned char b[4] = {0, 0, 0, 0};
      if (!r.read(reinterpret_cast<char*>(b), static_cast<std::size_t>(type.bytes))) {
        throw InputError(src + ": the binary PLY ends inside element '" + e + "' " + str(i));
      }
      std::uint32_t u = 0;
      for (int k = 0; k < type.bytes; ++k) {
        const int at = big_endian ? k : type.bytes - 1 - k;
        u = (u << 8) | b[at];
      }
      long long v = u;
      if (type.is_signed && (u >> (8 * type.bytes - 1)) != 0) {
        v = static_cast<long long>(u) - (1LL << (8 * type.bytes));
      }
      if (v < 0) {
        throw InputError(src + ": binary PLY element '" + e + "' " + str(i) +
                         " has a list of negative length " + std::to_string(v));
      }
      return static_cast<u64>(v);
    };
    for (const PlyElement& e : elements) {
      for (u64 i = 0; i < e.count; ++i) {
        for (const PlyProperty& p : e.properties) {
          u64 size = static_cast<u64>(p.type->bytes);
          if (p.count_type) {
            const u64 k = read_count(*p.count_type, e.name, i);
            if (k > r.remaining() / size) {
              throw InputError(src + ": binary PLY element '" + e.name + "' " + str(i) +
                               " has a list of " + str(k) + " values, more than the " +
                               str(r.remaining()) + " bytes left hold");
            }
            if (e.faces() && p.vertex_indices) add_face(k, "element 'face' " + str(i));
            size *= k;
          }
          if (!r.skip(size)) {
            throw InputError(src + ": the binary PLY ends inside element '" + e.name + "' " +
                             str(i));
          }
        }
      }
    }
  } else {
    for (const PlyElement& e : elements) {
      for (u64 i = 0; i < e.count; ++i) {
        if (!next_line(line, flavour)) {
          throw InputError(src + ": the ASCII PLY ends before element '" + e.name + "' " + str(i) +
                           " (the header says " + str(e.count) + ")");
        }
        const auto t = split_blanks(line);
        std::size_t at = 0;
        auto bad = [&](const std::string& what) {
          refuse("element '" + e.name + "' " + str(i) + ": " + what);
        };
        for (const PlyProperty& p : e.properties) {
          u64 k = 1;
          if (p.count_type) {
            long long v = 0;
            if (at >= t.size() || !ply_integer(t[at], *p.count_type, v) || v < 0) {
              bad("expected a list length (" + std::string(p.count_type->name) + ")");
            }
            ++at;
            k = static_cast<u64>(v);
            if (k > t.size() - at) {
              bad("a list of " + str(k) + " values, but the line has " + str(t.size() - at) +
                  " more");
            }
            if (e.faces() && p.vertex_indices) {
              add_face(k, "line " + str(lineno) + ": element 'face' " + str(i));
            }
          }
          for (u64 j = 0; j < k; ++j, ++at) {
            long long v = 0;
            if (at >= t.size()) bad("too few values on the line");
            const bool ok = p.type->integer ? ply_integer(t[at], *p.type, v) : ply_real(t[at]);
            if (!ok) bad("'" + t[at].substr(0, 40) + "' is not a " + p.type->name);
          }
        }
        if (at != t.size()) {
          bad(str(t.size() - at) + " values more than its properties take");
        }
      }
    }
    while (next_line(line, flavour)) {
      if (!split_blanks(line).empty()) refuse("content after the last element");
    }
  }
  return {MeshInputFormat::ply, flavour, bytes, triangles, vertices};
}

}  // namespace

MeshInputFormat mesh_input_format(std::string_view hint, std::string_view source) {
  std::string h(hint);
  if (!h.empty() && h[0] == '.') h.erase(0, 1);
  for (char& c : h)
    c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (h == "stl") return MeshInputFormat::stl;
  if (h == "obj") return MeshInputFormat::obj;
  if (h == "ply") return MeshInputFormat::ply;
  throw InputError(std::string(source) + ": the mesh format '" + std::string(hint) +
                   "' is not read: sagmill reads STL (.stl), OBJ (.obj) and PLY (.ply), whose "
                   "size it can bound before reading them (docs/security.md); convert the "
                   "mesh to one of them");
}

const char* mesh_format_extension(MeshInputFormat format) {
  switch (format) {
    case MeshInputFormat::stl:
      return "stl";
    case MeshInputFormat::obj:
      return "obj";
    case MeshInputFormat::ply:
      return "ply";
  }
  return "";
}

MeshInputSurvey precheck_mesh_input(std::istream& in, std::uint64_t bytes, MeshInputFormat format,
                                    const MeshImportOptions& o, std::string_view source) {
  const std::string src(source);
  if (bytes == 0) throw InputError(src + ": mesh file is empty");
  if (bytes > o.max_file_bytes) {
    throw InputError(src + ": mesh file is " + str(bytes) + " bytes, more than the " +
                     str(o.max_file_bytes) + " any mesh file may have");
  }
  Reader r(in, bytes, src);
  switch (format) {
    case MeshInputFormat::stl:
      return check_stl(r, bytes, o, src);
    case MeshInputFormat::obj:
      return check_obj(r, bytes, o, src);
    case MeshInputFormat::ply:
      return check_ply(r, bytes, o, src);
  }
  throw InputError(src + ": unknown mesh format");
}

MeshInputSurvey precheck_mesh_input(std::string_view bytes, MeshInputFormat format,
                                    const MeshImportOptions& o, std::string_view source) {
  ViewBuf buf(bytes);
  std::istream in(&buf);
  return precheck_mesh_input(in, bytes.size(), format, o, source);
}

}  // namespace sagmill::dem
