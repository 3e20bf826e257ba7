#include "scene/tokenizer.h"

#include <gtest/gtest.h>

namespace prism {
namespace {

TEST(Tokenizer, KindsTextAndPositions) {
  Tokenizer tok("Shape \"sphere\" # comment\n  [ 1 -2.5e1 ] \"a \\\"q\\\"\"", "f.pbrt");
  Token t = tok.next();
  EXPECT_EQ(t.kind, Token::Kind::word);
  EXPECT_EQ(t.text, "Shape");
  EXPECT_EQ(t.line, 1);
  EXPECT_EQ(t.column, 1);
  t = tok.next();
  EXPECT_EQ(t.kind, Token::Kind::string);
  EXPECT_EQ(t.text, "sphere");
  EXPECT_EQ(t.column, 7);
  EXPECT_EQ(tok.peek().kind, Token::Kind::open_bracket);
  t = tok.next();
  EXPECT_EQ(t.line, 2);
  EXPECT_EQ(t.column, 3);
  t = tok.next();
  EXPECT_EQ(t.kind, Token::Kind::number);
  EXPECT_EQ(t.text, "1");
  t = tok.next();
  EXPECT_EQ(t.text, "-2.5e1");
  EXPECT_EQ(tok.next().kind, Token::Kind::close_bracket);
  t = tok.next();
  EXPECT_EQ(t.kind, Token::Kind::string);
  EXPECT_EQ(t.text, "a \"q\"");
  EXPECT_EQ(tok.next().kind, Token::Kind::end);
  EXPECT_EQ(tok.next().kind, Token::Kind::end);
}

TEST(Tokenizer, UnterminatedStringIsAnErrorAtItsStart) {
  Tokenizer tok("\n  \"abc", "f.pbrt");
  try {
    tok.next();
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "f.pbrt:2:3: unterminated string: expected a closing '\"'");
  }
}

TEST(Tokenizer, UnexpectedCharacter) {
  Tokenizer tok("  @", "f.pbrt");
  EXPECT_THROW(
      {
        try {
          tok.next();
        } catch (const InputError& e) {
          EXPECT_EQ(std::string(e.what()), "f.pbrt:1:3: unexpected character '@'");
          throw;
        }
      },
      InputError);
}

}  // namespace
}  // namespace prism
