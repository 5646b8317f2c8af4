#include "io/step_parts.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <string_view>

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

namespace citymorph::io {
namespace {

// The file mapped read-only; pages already scanned can be dropped, so that a scan of a large file does not keep
// it all resident.
class MappedFile {
 public:
  explicit MappedFile(const std::string& path) {
    fd_ = ::open(path.c_str(), O_RDONLY);
    if (fd_ < 0) return;
    struct stat st {};
    if (::fstat(fd_, &st) != 0 || st.st_size <= 0) return;
    size_ = static_cast<std::uint64_t>(st.st_size);
    void* p = ::mmap(nullptr, size_, PROT_READ, MAP_PRIVATE, fd_, 0);
    if (p == MAP_FAILED) {
      size_ = 0;
      return;
    }
    data_ = static_cast<const char*>(p);
    ::madvise(p, size_, MADV_SEQUENTIAL);
  }
  ~MappedFile() {
    if (data_) ::munmap(const_cast<char*>(data_), size_);
    if (fd_ >= 0) ::close(fd_);
  }
  MappedFile(const MappedFile&) = delete;
  MappedFile& operator=(const MappedFile&) = delete;

  const char* data() const { return data_; }
  std::uint64_t size() const { return data_ ? size_ : 0; }
  void drop_before(std::uint64_t offset) {  // the pages wholly before offset leave memory (read again if touched)
    const std::uint64_t page = static_cast<std::uint64_t>(::sysconf(_SC_PAGESIZE));
    const std::uint64_t end = offset / page * page;
    if (end > dropped_) ::madvise(const_cast<char*>(data_) + dropped_, end - dropped_, MADV_DONTNEED);
    dropped_ = std::max(dropped_, end);
  }

 private:
  int fd_ = -1;
  const char* data_ = nullptr;
  std::uint64_t size_ = 0, dropped_ = 0;
};

constexpr std::uint64_t kMaxId = 0xffffffffu;

// The characters that matter inside a record: its end, a string, a comment, a reference.
constexpr auto kSpecial = [] {
  std::array<bool, 256> table{};
  for (unsigned char c : {';', '\'', '/', '#'}) table[c] = true;
  return table;
}();

bool is_space(char c) { return c == ' ' || c == '\n' || c == '\r' || c == '\t'; }
bool is_digit(char c) { return c >= '0' && c <= '9'; }

// Moves i past a string ('...' with '' inside) or a comment (/* ... */) that starts at i, if one does; false when
// it does not end.
bool skip_string_or_comment_at(std::string_view s, std::uint64_t& i) {
  const std::uint64_t n = s.size();
  if (s[i] == '\'') {
    for (++i; i < n; ++i)
      if (s[i] == '\'') {
        if (i + 1 < n && s[i + 1] == '\'') ++i;
        else break;
      }
    if (i >= n) return false;
    ++i;
    return true;
  }
  if (s[i] == '/' && i + 1 < n && s[i + 1] == '*') {
    const std::size_t close = s.find("*/", i + 2);
    if (close == std::string_view::npos) return false;
    i = close + 2;
    return true;
  }
  return true;
}

// The data section's entity records: where each is, what it refers to, whether it is a solid.
// 32-bit ids and counts keep a city's millions of records small; larger files are read whole.
struct Records {
  std::vector<std::uint64_t> begin;  // record i is the bytes [begin[i], begin[i] + length[i]) "#id=...;"
  std::vector<std::uint32_t> length;
  std::vector<std::uint32_t> id;
  std::vector<std::uint32_t> refs_begin;  // record i refers to refs[refs_begin[i] .. refs_begin[i+1])
  std::vector<std::uint32_t> refs;        // entity ids, then record indices once resolved
  std::vector<char> solid;
  std::uint64_t end(std::size_t i) const { return begin[i] + length[i]; }
  std::uint64_t data_begin = 0, data_end = 0;
};

// A cursor over the mapped file, with the lexical steps the scan takes.
struct Cursor {
  const char* s;
  std::uint64_t n, i = 0;

  bool skip_string_or_comment() { return skip_string_or_comment_at(std::string_view(s, n), i); }
  bool at_word(const char* word) const {
    const std::size_t len = std::strlen(word);
    return i + len <= n && std::memcmp(s + i, word, len) == 0;
  }
  // Past blanks and comments; false when a comment does not end.
  bool skip_blank() {
    while (i < n && (is_space(s[i]) || (s[i] == '/' && i + 1 < n && s[i + 1] == '*')))
      if (is_space(s[i])) ++i;
      else if (!skip_string_or_comment()) return false;
    return true;
  }
  // A decimal number of at most kMaxId at i (i past it); false when there is none or it is larger.
  bool number(std::uint64_t& value) {
    value = 0;
    if (i >= n || !is_digit(s[i])) return false;
    while (i < n && is_digit(s[i])) {
      value = value * 10 + static_cast<std::uint64_t>(s[i++] - '0');
      if (value > kMaxId) return false;
    }
    return true;
  }
};

// The header: up to the first "DATA;" outside strings and comments. The cursor ends after it.
bool skip_header(Cursor& c) {
  while (true) {
    if (c.i >= c.n) return false;
    if (c.s[c.i] == '\'' || c.s[c.i] == '/') {
      const std::uint64_t before = c.i;
      if (!c.skip_string_or_comment()) return false;
      if (c.i == before) ++c.i;
      continue;
    }
    if (c.at_word("DATA") && (c.i == 0 || !std::isalnum(static_cast<unsigned char>(c.s[c.i - 1])))) {
      c.i += 4;
      if (!c.skip_blank()) return false;
      if (c.i < c.n && c.s[c.i] == ';') {
        ++c.i;
        return true;
      }
      continue;
    }
    ++c.i;
  }
}

// One record "#id=TYPE(...);" at the cursor, added to r with the ids it refers to; the cursor ends after it.
bool scan_record(Cursor& c, Records& r) {
  const std::uint64_t begin = c.i++;
  std::uint64_t id = 0;
  if (!c.number(id)) return false;
  if (!c.skip_blank() || c.i >= c.n || c.s[c.i] != '=') return false;
  ++c.i;
  if (!c.skip_blank() || c.i >= c.n) return false;
  const std::uint64_t name = c.i;
  while (c.i < c.n && (std::isalnum(static_cast<unsigned char>(c.s[c.i])) || c.s[c.i] == '_')) ++c.i;
  const std::string_view type(c.s + name, c.i - name);
  r.solid.push_back(type == "MANIFOLD_SOLID_BREP" || type == "BREP_WITH_VOIDS");
  if (r.refs.size() > kMaxId) return false;
  r.refs_begin.push_back(static_cast<std::uint32_t>(r.refs.size()));
  while (true) {
    while (c.i < c.n && !kSpecial[static_cast<unsigned char>(c.s[c.i])]) ++c.i;
    if (c.i >= c.n) return false;
    const char ch = c.s[c.i];
    if (ch == ';') break;
    if (ch == '\'' || ch == '/') {
      const std::uint64_t before = c.i;
      if (!c.skip_string_or_comment()) return false;
      if (c.i == before) ++c.i;
      continue;
    }
    if (ch == '#') {
      ++c.i;
      std::uint64_t ref = 0;
      const std::uint64_t digits_at = c.i;
      if (c.number(ref)) r.refs.push_back(static_cast<std::uint32_t>(ref));
      else if (c.i != digits_at) return false;  // a reference larger than kMaxId
      continue;
    }
    ++c.i;
  }
  if (++c.i - begin > kMaxId) return false;
  r.begin.push_back(begin);
  r.length.push_back(static_cast<std::uint32_t>(c.i - begin));
  r.id.push_back(static_cast<std::uint32_t>(id));
  return true;
}

// Scans the file's data section; false when it is not a plain exchange file (one data section, records "#n=...;").
bool scan(MappedFile& file, Records& r) {
  Cursor c{file.data(), file.size()};
  if (!skip_header(c)) return false;
  r.data_begin = c.i;
  constexpr std::uint64_t kDropEvery = 64u << 20;
  std::uint64_t next_drop = kDropEvery;
  while (true) {
    if (!c.skip_blank() || c.i >= c.n) return false;
    if (c.at_word("ENDSEC")) {
      r.data_end = c.i;
      break;
    }
    if (c.s[c.i] != '#' || !scan_record(c, r)) return false;
    if (c.i > next_drop) {
      file.drop_before(c.i);
      next_drop = c.i + kDropEvery;
    }
  }
  r.refs_begin.push_back(static_cast<std::uint32_t>(r.refs.size()));
  // The trailer: "ENDSEC;" and the end of the exchange file, nothing else (no second data section).
  c.i += 6;
  if (!c.skip_blank() || c.i >= c.n || c.s[c.i] != ';') return false;
  ++c.i;
  return c.skip_blank() && c.at_word("END-ISO-10303-21");
}

constexpr std::int32_t kNoOwner = -1, kShared = -2;
constexpr std::uint32_t kNone = 0xffffffffu;

// Entity ids to record indices, and every reference turned into the index of the record it names; nullopt when
// ids are too sparse (at worst a few times over; else the file is read whole), given twice, or a reference names
// nothing.
std::optional<std::vector<std::uint32_t>> resolve_references(Records& r) {
  const std::size_t records = r.id.size();
  const std::uint64_t max_id = *std::max_element(r.id.begin(), r.id.end());
  if (max_id > 16 * static_cast<std::uint64_t>(records) + 1024 || records >= kMaxId) return std::nullopt;
  std::vector<std::uint32_t> index(max_id + 1, kNone);
  for (std::size_t k = 0; k < records; ++k) {
    if (index[r.id[k]] != kNone) return std::nullopt;
    index[r.id[k]] = static_cast<std::uint32_t>(k);
  }
  for (std::uint32_t& ref : r.refs) {
    if (ref > max_id || index[ref] == kNone) return std::nullopt;
    ref = index[ref];
  }
  return index;
}

// Each record's owner: the one solid (its number in solid_records) whose entities it is among, kShared for two or
// more, kNoOwner for none; nullopt when a solid lies inside another.
std::optional<std::vector<std::int32_t>> assign_owners(const Records& r, const std::vector<std::size_t>& solid_records) {
  std::vector<std::int32_t> owner(r.id.size(), kNoOwner);
  std::vector<std::uint32_t> stack;
  for (std::size_t s = 0; s < solid_records.size(); ++s) {
    const std::size_t root = solid_records[s];
    if (owner[root] != kNoOwner) return std::nullopt;
    owner[root] = static_cast<std::int32_t>(s);
    stack.assign(1, static_cast<std::uint32_t>(root));
    while (!stack.empty()) {
      const std::uint32_t k = stack.back();
      stack.pop_back();
      for (std::uint32_t e = r.refs_begin[k]; e < r.refs_begin[k + 1]; ++e) {
        const std::uint32_t child = r.refs[e];
        const std::int32_t mark = owner[k] == kShared ? kShared : static_cast<std::int32_t>(s);
        if (owner[child] == mark || owner[child] == kShared) continue;
        if (r.solid[child]) return std::nullopt;
        owner[child] = owner[child] == kNoOwner ? mark : kShared;
        stack.push_back(child);
      }
    }
  }
  return owner;
}

// The one record outside the solids that refers into them: the representation listing every solid once. Returns
// its index and the solid numbers in its order; nullopt when there is none, two, or it lists a solid twice or not
// at all, or a record outside refers to a solid's entity other than the solid itself.
std::optional<std::pair<std::size_t, std::vector<std::size_t>>> find_representation(
    const Records& r, const std::vector<std::int32_t>& owner, std::size_t solids) {
  std::int64_t representation = -1;
  for (std::size_t k = 0; k < r.id.size(); ++k) {
    if (owner[k] != kNoOwner) continue;
    bool into_solids = false;
    for (std::uint32_t e = r.refs_begin[k]; e < r.refs_begin[k + 1]; ++e) {
      const std::uint32_t child = r.refs[e];
      if (owner[child] == kNoOwner) continue;
      if (!r.solid[child]) return std::nullopt;
      into_solids = true;
    }
    if (!into_solids) continue;
    if (representation >= 0) return std::nullopt;
    representation = static_cast<std::int64_t>(k);
  }
  if (representation < 0) return std::nullopt;
  std::vector<std::size_t> order;
  std::vector<char> listed(solids, 0);
  const std::size_t rep = static_cast<std::size_t>(representation);
  for (std::uint32_t e = r.refs_begin[rep]; e < r.refs_begin[rep + 1]; ++e) {
    const std::uint32_t child = r.refs[e];
    if (!r.solid[child]) continue;
    const std::size_t s = static_cast<std::size_t>(owner[child]);
    if (listed[s]++) return std::nullopt;
    order.push_back(s);
  }
  if (order.size() != solids) return std::nullopt;
  return std::make_pair(rep, std::move(order));
}

// Parts: runs of solids in the representation's order, each of about part_bytes of the solids' own entities.
// Returns each solid's part.
std::vector<std::size_t> plan_parts(const Records& r, const std::vector<std::int32_t>& owner,
                                    const std::vector<std::size_t>& order, std::uint64_t part_bytes, StepParts& out) {
  std::vector<std::uint64_t> solid_bytes(order.size(), 0);
  for (std::size_t k = 0; k < r.id.size(); ++k)
    if (owner[k] >= 0) solid_bytes[static_cast<std::size_t>(owner[k])] += r.length[k];
  std::vector<std::size_t> part_of(order.size(), 0);
  std::uint64_t bytes = 0;
  for (std::size_t pos = 0; pos < order.size(); ++pos) {
    if (out.parts.empty() || (bytes >= part_bytes && part_bytes > 0)) {
      out.parts.emplace_back();
      out.parts.back().first_solid = pos;
      bytes = 0;
    }
    ++out.parts.back().solids;
    bytes += solid_bytes[order[pos]];
    part_of[order[pos]] = out.parts.size() - 1;
  }
  return part_of;
}

// Each part's byte ranges: its solids' records and every record of no solid or of several, in the file's order
// (consecutive records in one range: what lies between them is only blanks and comments). The representation is
// left out: each part gets its own.
void part_spans(const Records& r, const std::vector<std::int32_t>& owner, const std::vector<std::size_t>& part_of,
                std::size_t rep, StepParts& out) {
  std::vector<std::int64_t> last(out.parts.size(), -2);
  auto add = [&](std::size_t p, std::size_t k) {
    auto& spans = out.parts[p].spans;
    if (last[p] == static_cast<std::int64_t>(k) - 1) spans.back().second = r.end(k);
    else spans.emplace_back(r.begin[k], r.end(k));
    last[p] = static_cast<std::int64_t>(k);
  };
  for (std::size_t k = 0; k < r.id.size(); ++k) {
    if (k == rep) continue;
    if (owner[k] >= 0) add(part_of[static_cast<std::size_t>(owner[k])], k);
    else
      for (std::size_t p = 0; p < out.parts.size(); ++p) add(p, k);
  }
}

// The representation's text for part p: references to other parts' solids left out of its list.
std::string representation_of_part(const std::string& text, std::size_t p, const Records& r,
                                   const std::vector<std::uint32_t>& index, const std::vector<std::int32_t>& owner,
                                   const std::vector<std::size_t>& part_of) {
  std::string rewritten;
  for (std::uint64_t i = 0; i < text.size();) {
    if (text[i] == '\'' || text[i] == '/') {  // a string or a comment, copied as it is
      const std::uint64_t from = i;
      skip_string_or_comment_at(text, i);  // ends: the scan saw this record end
      if (i == from) ++i;
      rewritten.append(text, from, i - from);
      continue;
    }
    if (text[i] != '#' || i == 0 || i + 1 >= text.size() || !is_digit(text[i + 1])) {  // not a reference
      rewritten += text[i++];
      continue;
    }
    std::uint64_t j = i + 1;
    std::uint64_t id = 0;
    while (j < text.size() && is_digit(text[j])) id = id * 10 + static_cast<std::uint64_t>(text[j++] - '0');
    const std::size_t k = index[id];  // every reference outside strings and comments was resolved
    if (!r.solid[k] || part_of[static_cast<std::size_t>(owner[k])] == p) {
      rewritten.append(text, i, j - i);
    } else if (j < text.size() && text[j] == ',') {
      ++j;  // "#a,": the reference and its comma
    } else if (!rewritten.empty() && rewritten.back() == ',') {
      rewritten.pop_back();  // ",#z)": the last of the list, with the comma before it
    }
    i = j;
  }
  return rewritten;
}

}  // namespace

std::optional<StepParts> split_step(const std::string& path, std::uint64_t part_bytes) {
  MappedFile file(path);
  if (!file.size()) return std::nullopt;
  Records r;
  if (!scan(file, r) || r.id.empty()) return std::nullopt;
  const auto index = resolve_references(r);
  if (!index) return std::nullopt;
  std::vector<std::size_t> solid_records;
  for (std::size_t k = 0; k < r.id.size(); ++k)
    if (r.solid[k]) solid_records.push_back(k);
  if (solid_records.empty() || solid_records.size() > 0x7fffffffu) return std::nullopt;
  const auto owner = assign_owners(r, solid_records);
  if (!owner) return std::nullopt;
  const auto representation = find_representation(r, *owner, solid_records.size());
  if (!representation) return std::nullopt;
  const auto& [rep, order] = *representation;

  StepParts out;
  out.path = path;
  out.data_begin = r.data_begin;
  out.data_end = r.data_end;
  out.size = file.size();
  out.solids = order.size();
  const std::vector<std::size_t> part_of = plan_parts(r, *owner, order, part_bytes, out);
  part_spans(r, *owner, part_of, rep, out);
  const std::string text(file.data() + r.begin[rep], r.length[rep]);
  for (std::size_t p = 0; p < out.parts.size(); ++p)
    out.parts[p].representation = representation_of_part(text, p, r, *index, *owner, part_of);
  return out;
}

std::string step_part_text(const StepParts& parts, std::size_t k) {
  const StepParts::Part& part = parts.parts.at(k);
  std::ifstream in(parts.path, std::ios::binary);
  if (!in) throw std::runtime_error(parts.path + ": cannot be read again");
  std::string text;
  auto copy = [&](std::uint64_t begin, std::uint64_t end) {
    const std::size_t at = text.size();
    text.resize(at + (end - begin));
    in.seekg(static_cast<std::streamoff>(begin));
    if (!in.read(text.data() + at, static_cast<std::streamsize>(end - begin)))
      throw std::runtime_error(parts.path + ": changed while it was read");
  };
  std::uint64_t bytes = parts.data_begin + (parts.size - parts.data_end) + part.representation.size() + 2;
  for (const auto& [b, e] : part.spans) bytes += e - b + 1;
  text.reserve(bytes);
  copy(0, parts.data_begin);
  text += '\n';
  for (const auto& [b, e] : part.spans) {
    copy(b, e);
    text += '\n';
  }
  text += part.representation;
  text += '\n';
  copy(parts.data_end, parts.size);
  return text;
}

}  // namespace citymorph::io
