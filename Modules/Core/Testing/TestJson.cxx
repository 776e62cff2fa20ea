// ReadIfPresent's own messages: an integer given as 3.5, a number outside its type's range, a
// value of the wrong type, an element of a list; ReadJsonFile's syntax errors quote no raw bytes.
#include "lumenJson.h"
#include "lumenOutput.h"
#include "lumenTestSupport.h"

#include <array>
#include <vector>

namespace
{
/// The message ReadIfPresent throws for `text` (a JSON object) read into a T at key "k".
template <class T>
std::string ErrorOf(const std::string& text)
{
  T value{};
  try
  {
    lumen::ReadIfPresent(lumen::Json::parse(text), "k", value, "run.json: path");
  }
  catch (const lumen::ParameterError& e)
  {
    return e.what();
  }
  return "no error";
}
} // namespace

TEST(Json, IntegersAreWholeNumbersInTheirTypesRange)
{
  EXPECT_EQ(ErrorOf<int>(R"({"k": 3.5})"), "run.json: path: key 'k': expected an integer, got 3.5");
  EXPECT_EQ(ErrorOf<int>(R"({"k": 1e30})"),
    "run.json: path: key 'k': 1e+30 is outside the range of an integer (-2147483648 ... "
    "2147483647)");
  EXPECT_EQ(ErrorOf<int>(R"({"k": 2147483648})"),
    "run.json: path: key 'k': 2147483648 is outside the range of an integer (-2147483648 ... "
    "2147483647)");
  EXPECT_EQ(ErrorOf<unsigned int>(R"({"k": -1})"),
    "run.json: path: key 'k': -1 is outside the range of a non-negative integer (0 ... "
    "4294967295)");
  EXPECT_EQ(
    ErrorOf<int>(R"({"k": "12"})"), "run.json: path: key 'k': expected an integer, got a string");
  EXPECT_EQ(
    ErrorOf<int>(R"({"k": true})"), "run.json: path: key 'k': expected an integer, got true");
  int whole = 0;
  lumen::ReadIfPresent(lumen::Json::parse(R"({"k": 40.0})"), "k", whole, "c");
  EXPECT_EQ(whole, 40);
  unsigned int large = 0;
  lumen::ReadIfPresent(lumen::Json::parse(R"({"k": 4294967295})"), "k", large, "c");
  EXPECT_EQ(large, 4294967295u);
  int negative = 0;
  lumen::ReadIfPresent(lumen::Json::parse(R"({"k": -2147483648})"), "k", negative, "c");
  EXPECT_EQ(negative, -2147483647 - 1);
}

TEST(Json, WrongTypesAreNamedInLumensWords)
{
  EXPECT_EQ(
    ErrorOf<double>(R"({"k": "2.5"})"), "run.json: path: key 'k': expected a number, got a string");
  EXPECT_EQ(
    ErrorOf<std::string>(R"({"k": 5})"), "run.json: path: key 'k': expected a string, got 5");
  EXPECT_EQ(ErrorOf<bool>(R"({"k": 1})"), "run.json: path: key 'k': expected true or false, got 1");
  using Point = std::array<double, 3>;
  using Roi = std::array<int, 6>;
  EXPECT_EQ(ErrorOf<Point>(R"({"k": [1, 2]})"),
    "run.json: path: key 'k': expected a list of 3, got a list");
  EXPECT_EQ(ErrorOf<Point>(R"({"k": [1, {}, 2]})"),
    "run.json: path: key 'k[1]': expected a number, got an object");
  EXPECT_EQ(ErrorOf<std::vector<std::vector<double>>>(R"({"k": [[1, 2], [3, null]]})"),
    "run.json: path: key 'k[1][1]': expected a number, got null");
  EXPECT_EQ(ErrorOf<Roi>(R"({"k": [0, 0, 0, 9, 9, 9.5]})"),
    "run.json: path: key 'k[5]': expected an integer, got 9.5");
  for (const char* text : { R"({"k": 3.5})", R"({"k": "x"})" })
  {
    EXPECT_EQ(ErrorOf<int>(text).find("json.exception"), std::string::npos);
  }
}

TEST(Json, SyntaxErrorsQuoteOnlyAShortPrintableExcerpt)
{
  lumen::test::ScratchFolder scratch;
  std::string bytes = "{\n  \"a\": 1,\n  \"b\": ";
  for (int i = 0; i < 200; ++i)
  {
    bytes += static_cast<char>(0x80 + (i * 37) % 128);
  }
  lumen::WriteTextFile(scratch / "noise.json", bytes);
  try
  {
    lumen::ReadJsonFile(scratch / "noise.json");
    ADD_FAILURE() << "no error";
  }
  catch (const lumen::Error& e)
  {
    const std::string message = e.what();
    EXPECT_NE(message.find("noise.json' is not valid JSON: syntax error at line 3, column 8"),
      std::string::npos)
      << message;
    EXPECT_LT(message.size(), (scratch / "noise.json").string().size() + 160) << message;
    for (const char c : message)
    {
      EXPECT_TRUE(c >= 0x20 && c < 0x7f) << "raw byte " << int(static_cast<unsigned char>(c));
    }
  }
  lumen::WriteTextFile(scratch / "empty.json", "  \n");
  EXPECT_THROW(lumen::ReadJsonFile(scratch / "empty.json"), lumen::Error);
  EXPECT_EQ(lumen::Excerpt(std::string("ab\x01\xff", 4)), "ab\\x01\\xFF");
  EXPECT_EQ(lumen::Excerpt(std::string(30, 'x'), 4), "xxxx...");
}

// A key holding a newline (found by fuzzing run.json): the error quotes it on one line.
TEST(Json, UnknownKeysAreQuotedOnOneLine)
{
  const lumen::Json object = lumen::Json::parse(R"({"plane_spaci\ng": 3})");
  try
  {
    lumen::CheckKnownKeys(object, { "plane_spacing" }, "path");
    ADD_FAILURE() << "no error";
  }
  catch (const lumen::Error& e)
  {
    EXPECT_STREQ(e.what(), "path: unknown key 'plane_spaci\\x0Ag' (known: plane_spacing)");
  }
}
