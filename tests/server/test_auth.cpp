// Unit tests of the bearer-token pieces of sloshd without a server: the constant-time comparison,
// the token file and the check of an Authorization header. The service tests (test_server.cpp)
// check the same rules through the real sloshd.
#include <gtest/gtest.h>
#include <stdlib.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "slosh/server/auth.hpp"

namespace {

namespace fs = std::filesystem;
using slosh::server::check_bearer;
using slosh::server::constant_time_equal;
using slosh::server::read_token_file;
using slosh::server::TokenFileError;

TEST(ConstantTimeEqual, EqualStringsAreEqual) {
  EXPECT_TRUE(constant_time_equal("s3cret-token", "s3cret-token"));
  EXPECT_TRUE(constant_time_equal(std::string("a\0b", 3), std::string("a\0b", 3)));
}

TEST(ConstantTimeEqual, ADifferenceAnywhereMakesThemDifferent) {
  EXPECT_FALSE(constant_time_equal("s3cret-token", "x3cret-token"));  // first byte
  EXPECT_FALSE(constant_time_equal("s3cret-token", "s3cret-tokem"));  // last byte
  EXPECT_FALSE(constant_time_equal("s3cret-token", "S3CRET-TOKEN"));  // case counts
}

TEST(ConstantTimeEqual, DifferentLengthsAreDifferentEvenAsPrefixes) {
  EXPECT_FALSE(constant_time_equal("s3cret", "s3cret-token"));
  EXPECT_FALSE(constant_time_equal("s3cret-token", "s3cret"));
  // the shorter one padded with zero bytes must still differ
  EXPECT_FALSE(constant_time_equal("ab", std::string("ab\0", 3)));
}

TEST(ConstantTimeEqual, EmptyEqualsOnlyEmpty) {
  EXPECT_TRUE(constant_time_equal("", ""));
  EXPECT_FALSE(constant_time_equal("", "t"));
  EXPECT_FALSE(constant_time_equal("t", ""));
}

TEST(CheckBearer, OnlyTheBearerSchemeWithTheRightTokenPasses) {
  const std::string token = "s3cret-token";
  EXPECT_FALSE(check_bearer("Bearer s3cret-token", token));
  EXPECT_FALSE(check_bearer("bearer s3cret-token", token));  // the scheme is case-insensitive
  EXPECT_TRUE(check_bearer("", token));
  EXPECT_TRUE(check_bearer("Bearer", token));
  EXPECT_TRUE(check_bearer("Bearer ", token));
  EXPECT_TRUE(check_bearer("Bearer s3cret", token));
  EXPECT_TRUE(check_bearer("Bearer s3cret-token2", token));
  EXPECT_TRUE(check_bearer("Bearer S3CRET-TOKEN", token));
  EXPECT_TRUE(check_bearer("s3cret-token", token));
  EXPECT_TRUE(check_bearer("Basic czNjcmV0LXRva2Vu", token));
  EXPECT_TRUE(check_bearer("Bearers3cret-token", token));
  // every refusal says why, without the token
  for (const char* header : {"", "Basic czNjcmV0LXRva2Vu", "Bearer s3cret"}) {
    const auto why = check_bearer(header, token);
    ASSERT_TRUE(why) << header;
    EXPECT_FALSE(why->empty());
    EXPECT_EQ(why->find(token), std::string::npos) << *why;
  }
}

class TokenFile : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string pattern = (fs::temp_directory_path() / "slosh-token-XXXXXX").string();
    ASSERT_TRUE(mkdtemp(pattern.data()));
    dir_ = pattern;
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  std::string write(const std::string& text) {
    const fs::path path = dir_ / "token";
    std::ofstream(path, std::ios::binary) << text;
    return path.string();
  }
  fs::path dir_;
};

TEST_F(TokenFile, FirstLineWithoutTrailingWhitespace) {
  EXPECT_EQ(read_token_file(write("s3cret-token")), "s3cret-token");
  EXPECT_EQ(read_token_file(write("s3cret-token\n")), "s3cret-token");
  EXPECT_EQ(read_token_file(write("s3cret-token \t\r\nsecond line\n")), "s3cret-token");
  EXPECT_EQ(read_token_file(write("  s3cret token\n")), "  s3cret token");  // only trailing
}

TEST_F(TokenFile, EmptyMissingOrDirectoryIsAnErrorNamingTheFile) {
  for (const std::string& text :
       {std::string(), std::string("\n"), std::string(" \r\n"), std::string("\nsecond line\n")}) {
    const std::string path = write(text);
    try {
      read_token_file(path);
      ADD_FAILURE() << "no error for '" << text << "'";
    } catch (const TokenFileError& e) {
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("empty"), std::string::npos) << e.what();
    }
  }
  const std::string missing = (dir_ / "missing").string();
  try {
    read_token_file(missing);
    ADD_FAILURE() << "no error for a missing file";
  } catch (const TokenFileError& e) {
    EXPECT_NE(std::string(e.what()).find(missing), std::string::npos) << e.what();
  }
  EXPECT_THROW(read_token_file(dir_.string()), TokenFileError);
}

}  // namespace
