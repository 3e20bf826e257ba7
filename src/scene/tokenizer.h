#pragma once
// The lexer of pbrt-v4 scene files: '#' comments to the end of the line, "quoted strings" (with
// \" \\ \n \t escapes), numbers, '[' and ']', and bare words (directive names, true/false).
// Tokens carry their 1-based line and column; the file name lives once in the Tokenizer.
#include <cstdint>
#include <string>
#include <string_view>

#include "util/error.h"

namespace prism {

struct Token {
  enum class Kind { word, string, number, open_bracket, close_bracket, end };
  Kind kind = Kind::end;
  std::string text;  // a string's contents with escapes resolved; otherwise the token as written
  int line = 0;
  int column = 0;
};

// "a word", "a string", … for messages.
std::string_view token_kind_name(Token::Kind kind);

class Tokenizer {
 public:
  // `file` names the text in locations; the text is copied.
  Tokenizer(std::string text, std::string file);

  // The next token (Kind::end at the end, repeatedly). Throws InputError for an unterminated
  // string or a character that starts no token.
  Token next();
  // The token next() would return, without consuming it.
  const Token& peek();

  const std::string& file() const { return file_; }
  FileLocation location(const Token& t) const { return {file_, t.line, t.column}; }

 private:
  Token scan();
  char current() const { return pos_ < text_.size() ? text_[pos_] : '\0'; }
  void advance();

  std::string text_;
  std::string file_;
  std::size_t pos_ = 0;
  int line_ = 1;
  int column_ = 1;
  bool has_peeked_ = false;
  Token peeked_;
};

}  // namespace prism
