#pragma once
// Message building. cat() appends its pieces into one string: g++ 12 reports false -Wrestrict
// warnings on some chains of std::string operator+ (GCC bug 105329), which -Werror makes fatal.
#include <cctype>
#include <charconv>
#include <optional>
#include <string>
#include <string_view>

namespace mcpl::model::detail {

template <class... Pieces>
std::string cat(const Pieces&... pieces) {
  std::string s;
  s.reserve((std::string_view(pieces).size() + ... + 0));
  (s.append(std::string_view(pieces)), ...);
  return s;
}

// The shortest text that reads back as v.
inline std::string num(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

// Small text scanners, instead of std::regex (whose libstdc++ 12 headers trip
// -Wmaybe-uninitialized under the sanitizers, and which is slow to build).

inline bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

inline std::string_view trim(std::string_view s) {
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

inline char lower(char c) { return static_cast<char>(std::tolower(static_cast<unsigned char>(c))); }

// Position of `word` in text at or after `from`, case-insensitively; npos if none.
inline std::size_t find_nocase(std::string_view text, std::string_view word, std::size_t from = 0) {
  for (std::size_t i = from; i + word.size() <= text.size(); ++i) {
    std::size_t k = 0;
    while (k < word.size() && lower(text[i + k]) == lower(word[k])) ++k;
    if (k == word.size()) return i;
  }
  return std::string_view::npos;
}

// Start of every opening tag <tag ...> (tag followed by a space, '/' or '>') in xml.
inline std::size_t find_open_tag(std::string_view xml, std::string_view tag, std::size_t from = 0) {
  for (std::size_t i = xml.find('<', from); i != std::string_view::npos; i = xml.find('<', i + 1)) {
    std::size_t j = i + 1;
    while (j < xml.size() && is_space(xml[j])) ++j;
    if (xml.substr(j, tag.size()) != tag) continue;
    const std::size_t after = j + tag.size();
    if (after < xml.size() && (is_space(xml[after]) || xml[after] == '/' || xml[after] == '>')) return i;
  }
  return std::string_view::npos;
}

// The text of the first <tag>...</tag> in xml, trimmed.
inline std::optional<std::string> element_text(std::string_view xml, std::string_view tag) {
  const std::size_t open = find_open_tag(xml, tag);
  if (open == std::string_view::npos) return std::nullopt;
  const std::size_t gt = xml.find('>', open);
  if (gt == std::string_view::npos || xml[gt - 1] == '/') return std::nullopt;
  const std::string close = cat("</", tag);
  const std::size_t end = xml.find(close, gt + 1);
  if (end == std::string_view::npos) return std::nullopt;
  return std::string(trim(xml.substr(gt + 1, end - gt - 1)));
}

// The value of attribute `name` in the tag text starting at xml[tag_start] (up to its '>').
inline std::optional<std::string> attribute_of_tag(std::string_view xml, std::size_t tag_start,
                                                   std::string_view name) {
  const std::size_t gt = xml.find('>', tag_start);
  const std::string_view tag = xml.substr(tag_start, gt == std::string_view::npos ? xml.size() - tag_start : gt - tag_start);
  for (std::size_t i = tag.find(name); i != std::string_view::npos; i = tag.find(name, i + 1)) {
    if (i == 0 || !is_space(tag[i - 1])) continue;
    std::size_t j = i + name.size();
    while (j < tag.size() && is_space(tag[j])) ++j;
    if (j >= tag.size() || tag[j] != '=') continue;
    ++j;
    while (j < tag.size() && is_space(tag[j])) ++j;
    if (j >= tag.size() || (tag[j] != '"' && tag[j] != '\'')) continue;
    const char quote = tag[j];
    const std::size_t end = tag.find(quote, j + 1);
    if (end == std::string_view::npos) return std::nullopt;
    return std::string(tag.substr(j + 1, end - j - 1));
  }
  return std::nullopt;
}

// The text between the brackets of "word [text]" or "words [text]" (case-insensitive), as
// urdfdom writes element names ("joint [hinge]", "Link [base]").
inline std::optional<std::string> bracketed_after(std::string_view text, std::string_view word) {
  for (std::size_t i = find_nocase(text, word); i != std::string_view::npos; i = find_nocase(text, word, i + 1)) {
    std::size_t j = i + word.size();
    if (j < text.size() && lower(text[j]) == 's') ++j;
    while (j < text.size() && is_space(text[j])) ++j;
    if (j >= text.size() || text[j] != '[') continue;
    const std::size_t end = text.find(']', j + 1);
    if (end == std::string_view::npos) continue;
    return std::string(text.substr(j + 1, end - j - 1));
  }
  return std::nullopt;
}

}  // namespace mcpl::model::detail
