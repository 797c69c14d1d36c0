// The bounds of the readers on hostile input: the size of an input file,
// the nesting depth of JSON, numbers beyond a double, arrays of many
// objects, and input echoed in messages (control characters escaped, long
// text cut short).
#include <gtest/gtest.h>

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "sting/core/errors.h"
#include "sting/io/input_file.h"
#include "sting/io/json_reader.h"
#include "sting/io/study_reader.h"

namespace sting {
namespace {

namespace fs = std::filesystem;
using namespace std::string_literals;

class TempFile {
 public:
  explicit TempFile(const std::string& text) {
    path_ = fs::temp_directory_path() /
            ("sting-limits-" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
             "-" + std::to_string(reinterpret_cast<std::uintptr_t>(this)) + ".json");
    std::ofstream(path_, std::ios::binary) << text;
  }
  ~TempFile() {
    std::error_code ec;
    fs::remove(path_, ec);
  }
  std::string path() const { return path_.string(); }

 private:
  fs::path path_;
};

std::string Nested(std::size_t depth) {
  return std::string(depth, '[') + std::string(depth, ']');
}

TEST(InputFile, SizeIsBounded) {
  const TempFile file(std::string(2000, ' ') + "{}");
  EXPECT_EQ(ReadInputFile(file.path(), 2002).size(), 2002u);
  try {
    ReadInputFile(file.path(), 2001);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), file.path());
    EXPECT_NE(e.message().find("larger than 2001 bytes"), std::string::npos) << e.what();
  }
  // A device that never ends is read in chunks up to the bound, not forever.
  try {
    ReadInputFile("/dev/zero", std::size_t{3} << 20);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "/dev/zero");
    EXPECT_NE(e.message().find("larger than 3 MiB"), std::string::npos) << e.what();
  }
  EXPECT_EQ(kMaxInputFileBytes, std::size_t{256} * 1024 * 1024);
  EXPECT_THROW(ReadInputFile(fs::temp_directory_path().string()), InputError);
}

TEST(JsonText, NestingDeeperThanTheBoundIsRefusedWithItsLine) {
  EXPECT_NO_THROW(ParseJsonText(Nested(kMaxJsonDepth), "ok.json"));
  // Brackets inside strings are not nesting.
  EXPECT_NO_THROW(ParseJsonText("{\"a\": \"" + std::string(1000, '[') + "\\\"{{\"}", "s.json"));
  try {
    ParseJsonText("{\"a\":\n  " + Nested(kMaxJsonDepth), "deep.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "deep.json");
    // The object is level 1; the 256th bracket of line 2 (column 3 + 255)
    // opens level 257.
    EXPECT_NE(e.message().find("line 2, column 258: the values are nested more than 256 deep"),
              std::string::npos)
        << e.what();
  }
}

TEST(JsonText, DeeplyNestedStudyFileIsBadInputNotACrash) {
  // 60,000 levels (a 120 kB file) overflowed the stack of the study reader.
  const TempFile file("{\"base\": {}, \"factors\": " + Nested(60000) + "}");
  try {
    ReadStudyFile(file.path());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), file.path());
    EXPECT_NE(e.message().find("line 1, column 280: the values are nested more than 256 deep"),
              std::string::npos)
        << e.what();
  }
}

TEST(JsonText, NumberBeyondADoubleNamesLineColumnAndPointer) {
  struct Case {
    std::string text;
    const char* pointer;
    const char* where;
    const char* number;
  };
  const Case cases[] = {
      {"{\"units\": \"US\",\n \"x\": [1, 1e999]}", "/x/1", "line 2, column 11", "1e999"},
      {"{\"a\": {\"b\": -2.5E+400}}", "/a/b", "line 1, column 13", "-2.5E+400"},
      {"[0, [1, 2, 1e309]]", "/1/2", "line 1, column 12", "1e309"},
      // 401 digits: too large for an integer, then for a double.
      {"{\"n\": 1" + std::string(400, '0') + "}", "/n", "line 1, column 7", "1000000000"},
  };
  for (const Case& c : cases) {
    try {
      ParseJsonText(c.text, "n.json");
      ADD_FAILURE() << c.text;
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), "n.json");
      EXPECT_EQ(e.pointer(), c.pointer) << e.what();
      EXPECT_NE(e.message().find(std::string(c.where) + ": the number " + c.number),
                std::string::npos)
          << e.what();
      EXPECT_NE(e.message().find("is out of range"), std::string::npos) << e.what();
    }
  }
  // The largest doubles and underflow to zero are numbers.
  EXPECT_EQ(ParseJsonText("[1.7976931348623157e308, 1e-999]", "n.json")[1].get<double>(), 0.0);
}

TEST(JsonText, AnArrayOfManyObjectsParsesInLinearTime) {
  // nlohmann 3.11.2's callback parser scanned the whole enclosing array at
  // the end of every object: 2e5 forces took about 20 s (1e5: 5 s). Read
  // straight, they take well under a second.
  constexpr int kCount = 200000;
  std::string text = "{\"forces\": [";
  for (int i = 0; i < kCount; ++i) text += (i ? ", " : "") + std::string("{\"x\": 1.5, \"fz\": 2}");
  text += "]}";
  const auto start = std::chrono::steady_clock::now();
  const nlohmann::json j = ParseJsonText(text, "many.json");
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(j["forces"].size(), static_cast<std::size_t>(kCount));
  EXPECT_EQ(j["forces"][kCount - 1]["fz"], 2);
  EXPECT_LT(seconds, 6.0);
  // The duplicate-key check still sees every object.
  try {
    ParseJsonText("{\"f\": [{\"x\": 1}, {\"x\": 1, \"x\": 2}]}", "d.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.pointer(), "/f/1/x");
  }
}

TEST(Echo, ControlCharactersAreEscapedAndLongInputIsCut) {
  EXPECT_EQ(EchoInput("a\0b\r\n\t\x1b[31m\x7f"s), "a\\0b\\r\\n\\t\\x1b[31m\\x7f");
  EXPECT_EQ(EchoInput(std::string(80, 'x')), std::string(80, 'x'));
  EXPECT_EQ(EchoInput(std::string(81, 'x')), std::string(80, 'x') + "...");
  EXPECT_EQ(EchoInput(std::string(10000000, '7')).size(), 83u);
  // Characters, not bytes: "é" is two bytes, one character, never split.
  std::string accents;
  for (int i = 0; i < 81; ++i) accents += "\xc3\xa9";
  EXPECT_EQ(EchoInput(accents), accents.substr(0, 160) + "...");
  EXPECT_EQ(EchoInput("abcdef", 3), "abc...");
}

TEST(Echo, AMessageIsNeverCutShortByANul) {
  const InputError e("f.json", "/name", "unknown material 'st\0eel' (known: steel)"s);
  const std::string what = e.what();  // as printed: up to the first NUL
  EXPECT_EQ(what, "f.json: /name: unknown material 'st\\0eel' (known: steel)");
  EXPECT_EQ(e.message(), "unknown material 'st\\0eel' (known: steel)");
  // A name with a NUL, through the reader.
  try {
    ParseJsonText("{\"a\": 1, \"a\\u0000b\": 2, \"a\\u0000b\": 3}", "k.json");
    FAIL();
  } catch (const InputError& ke) {
    EXPECT_NE(std::string(ke.what()).find("the key 'a\\0b' is given twice in this object"),
              std::string::npos)
        << ke.what();
  }
}

}  // namespace
}  // namespace sting
