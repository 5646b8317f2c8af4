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

// Scans the file's data section; false when it is not a plain exchange file (one data section, records "#n=...;").
bool scan(MappedFile& file, Records& r) {
  const char* s = file.data();
  const std::uint64_t n = file.size();
  std::uint64_t i = 0;
  auto skip_string_or_comment = [&] { return skip_string_or_comment_at(std::string_view(s, n), i); };
  auto at_word = [&](const char* word) {
    const std::size_t len = std::strlen(word);
    return i + len <= n && std::memcmp(s + i, word, len) == 0;
  };
  auto skip_blank = [&]() -> bool {
    while (i < n && (is_space(s[i]) || (s[i] == '/' && i + 1 < n && s[i + 1] == '*')))
      if (is_space(s[i])) ++i;
      else if (!skip_string_or_comment()) return false;
    return true;
  };
  // The header: up to the first "DATA;" outside strings and comments.
  while (true) {
    if (i >= n) return false;
    if (s[i] == '\'' || s[i] == '/') {
      const std::uint64_t before = i;
      if (!skip_string_or_comment()) return false;
      if (i == before) ++i;
      continue;
    }
    if (at_word("DATA") && (i == 0 || !std::isalnum(static_cast<unsigned char>(s[i - 1])))) {
      i += 4;
      if (!skip_blank()) return false;
      if (i < n && s[i] == ';') {
        r.data_begin = ++i;
        break;
      }
      continue;
    }
    ++i;
  }
  constexpr std::uint64_t kDropEvery = 64u << 20;
  std::uint64_t next_drop = kDropEvery;
  while (true) {
    if (!skip_blank() || i >= n) return false;
    if (at_word("ENDSEC")) {
      r.data_end = i;
      break;
    }
    if (s[i] != '#') return false;
    const std::uint64_t begin = i++;
    std::uint64_t id = 0;
    if (i >= n || !is_digit(s[i])) return false;
    while (i < n && is_digit(s[i])) {
      id = id * 10 + static_cast<std::uint64_t>(s[i++] - '0');
      if (id > kMaxId) return false;
    }
    if (!skip_blank() || i >= n || s[i] != '=') return false;
    ++i;
    if (!skip_blank() || i >= n) return false;
    std::uint64_t name = i;
    while (i < n && (std::isalnum(static_cast<unsigned char>(s[i])) || s[i] == '_')) ++i;
    const std::string_view type(s + name, i - name);
    r.solid.push_back(type == "MANIFOLD_SOLID_BREP" || type == "BREP_WITH_VOIDS");
    if (r.refs.size() > kMaxId) return false;
    r.refs_begin.push_back(static_cast<std::uint32_t>(r.refs.size()));
    while (true) {
      while (i < n && !kSpecial[static_cast<unsigned char>(s[i])]) ++i;
      if (i >= n) return false;
      const char c = s[i];
      if (c == ';') break;
      if (c == '\'' || c == '/') {
        const std::uint64_t before = i;
        if (!skip_string_or_comment()) return false;
        if (i == before) ++i;
        continue;
      }
      if (c == '#') {
        ++i;
        std::uint64_t ref = 0;
        bool digits = false;
        while (i < n && is_digit(s[i])) {
          ref = ref * 10 + static_cast<std::uint64_t>(s[i++] - '0');
          digits = true;
          if (ref > kMaxId) return false;
        }
        if (digits) r.refs.push_back(static_cast<std::uint32_t>(ref));
        continue;
      }
      ++i;
    }
    if (++i - begin > kMaxId) return false;
    r.begin.push_back(begin);
    r.length.push_back(static_cast<std::uint32_t>(i - begin));
    r.id.push_back(static_cast<std::uint32_t>(id));
    if (i > next_drop) {
      file.drop_before(i);
      next_drop = i + kDropEvery;
    }
  }
  r.refs_begin.push_back(static_cast<std::uint32_t>(r.refs.size()));
  // The trailer: "ENDSEC;" and the end of the exchange file, nothing else (no second data section).
  i += 6;
  if (!skip_blank() || i >= n || s[i] != ';') return false;
  ++i;
  if (!skip_blank() || !at_word("END-ISO-10303-21")) return false;
  return true;
}

constexpr std::int32_t kNoOwner = -1, kShared = -2;
constexpr std::uint32_t kNone = 0xffffffffu;

}  // namespace

std::optional<StepParts> split_step(const std::string& path, std::uint64_t part_bytes) {
  MappedFile file(path);
  if (!file.size()) return std::nullopt;
  Records r;
  if (!scan(file, r) || r.id.empty()) return std::nullopt;
  const std::size_t records = r.id.size();

  // Entity ids to record indices (ids are sparse at worst a few times over; else the file is read whole).
  const std::uint64_t max_id = *std::max_element(r.id.begin(), r.id.end());
  if (max_id > 16 * static_cast<std::uint64_t>(records) + 1024 || records >= kMaxId) return std::nullopt;
  std::vector<std::uint32_t> index(max_id + 1, kNone);
  for (std::size_t k = 0; k < records; ++k) {
    if (index[r.id[k]] != kNone) return std::nullopt;  // an id given twice
    index[r.id[k]] = static_cast<std::uint32_t>(k);
  }
  for (std::uint32_t& ref : r.refs) {
    if (ref > max_id || index[ref] == kNone) return std::nullopt;  // a reference to nothing
    ref = index[ref];
  }

  // Each record's owner: the one solid whose entities it is among, kShared for two or more, kNoOwner for none.
  std::vector<std::size_t> solid_records;
  for (std::size_t k = 0; k < records; ++k)
    if (r.solid[k]) solid_records.push_back(k);
  if (solid_records.empty()) return std::nullopt;
  if (solid_records.size() > 0x7fffffffu) return std::nullopt;
  std::vector<std::int32_t> owner(records, kNoOwner);
  std::vector<std::uint32_t> stack;
  for (std::size_t s = 0; s < solid_records.size(); ++s) {
    const std::size_t root = solid_records[s];
    if (owner[root] != kNoOwner) return std::nullopt;  // a solid inside another solid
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

  // The one record outside the solids that refers into them: the representation listing every solid once.
  std::int64_t representation = -1;
  for (std::size_t k = 0; k < records; ++k) {
    if (owner[k] != kNoOwner) continue;
    bool into_solids = false;
    for (std::uint32_t e = r.refs_begin[k]; e < r.refs_begin[k + 1]; ++e) {
      const std::uint32_t child = r.refs[e];
      if (owner[child] == kNoOwner) continue;
      if (!r.solid[child]) return std::nullopt;  // refers to a solid's entity other than the solid itself
      into_solids = true;
    }
    if (!into_solids) continue;
    if (representation >= 0) return std::nullopt;  // two records list solids
    representation = static_cast<std::int64_t>(k);
  }
  if (representation < 0) return std::nullopt;
  std::vector<std::size_t> order;  // solid numbers (as in solid_records) in the representation's order
  std::vector<char> listed(solid_records.size(), 0);
  const std::size_t rep = static_cast<std::size_t>(representation);
  for (std::uint32_t e = r.refs_begin[rep]; e < r.refs_begin[rep + 1]; ++e) {
    const std::uint32_t child = r.refs[e];
    if (!r.solid[child]) continue;
    const std::size_t s = static_cast<std::size_t>(owner[child]);
    if (listed[s]++) return std::nullopt;
    order.push_back(s);
  }
  if (order.size() != solid_records.size()) return std::nullopt;

  // Parts: runs of solids in the representation's order, each of about part_bytes of the solids' own entities.
  std::vector<std::uint64_t> solid_bytes(solid_records.size(), 0);
  for (std::size_t k = 0; k < records; ++k)
    if (owner[k] >= 0) solid_bytes[static_cast<std::size_t>(owner[k])] += r.length[k];
  StepParts out;
  out.path = path;
  out.data_begin = r.data_begin;
  out.data_end = r.data_end;
  out.size = file.size();
  out.solids = order.size();
  std::vector<std::size_t> part_of(solid_records.size(), 0);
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

  // Each part's byte ranges: its solids' records and every record of no solid or of several, in the file's order
  // (consecutive records in one range: what lies between them is only blanks and comments).
  std::vector<std::int64_t> last(out.parts.size(), -2);
  auto add = [&](std::size_t p, std::size_t k) {
    auto& spans = out.parts[p].spans;
    if (last[p] == static_cast<std::int64_t>(k) - 1) spans.back().second = r.end(k);
    else spans.emplace_back(r.begin[k], r.end(k));
    last[p] = static_cast<std::int64_t>(k);
  };
  for (std::size_t k = 0; k < records; ++k) {
    if (k == rep) continue;
    if (owner[k] >= 0) add(part_of[static_cast<std::size_t>(owner[k])], k);
    else
      for (std::size_t p = 0; p < out.parts.size(); ++p) add(p, k);
  }

  // The representation rewritten per part: references to other parts' solids left out of its list.
  const std::string text(file.data() + r.begin[rep], r.length[rep]);
  for (std::size_t p = 0; p < out.parts.size(); ++p) {
    std::string& rewritten = out.parts[p].representation;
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
      const std::size_t k = index[id];  // every reference outside strings and comments was resolved above
      if (!r.solid[k] || part_of[static_cast<std::size_t>(owner[k])] == p) {
        rewritten.append(text, i, j - i);
      } else if (j < text.size() && text[j] == ',') {
        ++j;  // "#a,": the reference and its comma
      } else if (!rewritten.empty() && rewritten.back() == ',') {
        rewritten.pop_back();  // ",#z)": the last of the list, with the comma before it
      }
      i = j;
    }
  }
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
