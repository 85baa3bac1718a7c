#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "client/core/favourites.hpp"

namespace howl {
namespace {

std::string TempPath(const std::string& name) {
  const auto dir =
      std::filesystem::temp_directory_path() /
      ("howl-favourites-" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
       "-" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
  std::filesystem::remove_all(dir);
  return (dir / name).string();
}

TEST(Favourites, SaveLoadAddRemove) {
  const std::string path = TempPath("sub/favourites.txt");
  std::vector<std::string> list;
  std::string error;
  ASSERT_TRUE(LoadFavourites(path, &list, &error));  // missing: empty
  EXPECT_TRUE(list.empty());
  EXPECT_TRUE(AddFavourite(&list, " 127.0.0.1:7777 "));
  EXPECT_TRUE(AddFavourite(&list, "den.example:7778"));
  EXPECT_FALSE(AddFavourite(&list, "127.0.0.1:7777"));  // already there
  EXPECT_FALSE(AddFavourite(&list, "two words"));
  EXPECT_FALSE(AddFavourite(&list, ":7777"));
  EXPECT_FALSE(AddFavourite(&list, ""));
  ASSERT_TRUE(SaveFavourites(path, list, &error)) << error;
  std::vector<std::string> loaded;
  ASSERT_TRUE(LoadFavourites(path, &loaded, &error)) << error;
  EXPECT_EQ(loaded, (std::vector<std::string>{"127.0.0.1:7777", "den.example:7778"}));
  EXPECT_TRUE(RemoveFavourite(&loaded, "127.0.0.1:7777"));
  EXPECT_FALSE(RemoveFavourite(&loaded, "127.0.0.1:7777"));
  EXPECT_EQ(loaded, (std::vector<std::string>{"den.example:7778"}));
}

TEST(Favourites, BadLinesAreReportedAndSkipped) {
  const std::string path = TempPath("favourites.txt");
  std::filesystem::create_directories(std::filesystem::path(path).parent_path());
  {
    std::ofstream out(path);
    out << "# my servers\n\n  a.example:1  \nnot an address\n"
        << std::string(5000, 'x') << "\nb.example\r\n";
  }
  std::vector<std::string> list;
  std::string error;
  EXPECT_FALSE(LoadFavourites(path, &list, &error));
  EXPECT_NE(error.find("favourites.txt:4"), std::string::npos) << error;
  EXPECT_EQ(list, (std::vector<std::string>{"a.example:1", "b.example"}));
}

TEST(Favourites, TheListIsBounded) {
  const std::string path = TempPath("favourites.txt");
  std::vector<std::string> list;
  for (size_t i = 0; i < kMaxFavourites + 10; ++i)
    AddFavourite(&list, "10.0.0." + std::to_string(i) + ":7777");
  EXPECT_EQ(list.size(), kMaxFavourites);
  std::string error;
  std::filesystem::create_directories(std::filesystem::path(path).parent_path());
  {
    std::ofstream out(path);
    for (size_t i = 0; i < 1000; ++i)
      out << "10.1.0." << i << ":7777\n";
  }
  ASSERT_TRUE(LoadFavourites(path, &list, &error)) << error;
  EXPECT_EQ(list.size(), kMaxFavourites);
}

}  // namespace
}  // namespace howl
