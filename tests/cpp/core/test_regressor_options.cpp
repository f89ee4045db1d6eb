#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "myoctl/core/regressor_options.h"

namespace myoctl {
namespace {

enum class Colour { kRed, kBlue };

Colour parse_colour(const std::string& where, const std::string& name) {
  if (name == "red") return Colour::kRed;
  if (name == "blue") return Colour::kBlue;
  throw std::invalid_argument(where + ": no colour '" + name + "'");
}

// The message of the std::invalid_argument f() throws ("" if none).
template <class F>
std::string error_of(F f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

const std::vector<std::string> kKnown = {"n", "x", "seed", "on", "colour"};

TEST(RegressorOptionReader, ReadsEachTypeAndFallsBackWhenAbsent) {
  const RegressorOptions o = {{"n", 30}, {"x", 2.5}, {"seed", (std::int64_t{1} << 62) + 1}, {"on", true},
                              {"colour", "blue"}};
  const RegressorOptionReader r("toy", o, kKnown);
  EXPECT_EQ(r.integer("n", 1, 1), 30);
  EXPECT_EQ(r.real("x", 0.0), 2.5);
  EXPECT_EQ(r.seed("seed", 0), (std::uint64_t{1} << 62) + 1);
  EXPECT_TRUE(r.flag("on", false));
  EXPECT_EQ(r.choice("colour", parse_colour, Colour::kRed), Colour::kBlue);
  const RegressorOptions none;
  const RegressorOptionReader d("toy", none, kKnown);
  EXPECT_EQ(d.integer("n", 7, 1), 7);
  EXPECT_EQ(d.real("x", -1.5), -1.5);
  EXPECT_EQ(d.seed("seed", 9), 9u);
  EXPECT_FALSE(d.flag("on", false));
  EXPECT_EQ(d.choice("colour", parse_colour, Colour::kBlue), Colour::kBlue);
}

TEST(RegressorOptionReader, AnIntIsARealNumberWhenExact) {
  const RegressorOptions o = {{"x", 3}};
  EXPECT_EQ(RegressorOptionReader("toy", o, kKnown).real("x", 0.0), 3.0);
  const RegressorOptions big = {{"x", (std::int64_t{1} << 53) + 1}};
  EXPECT_NE(error_of([&] { RegressorOptionReader("toy", big, kKnown).real("x", 0.0); }).find("2^53"),
            std::string::npos);
}

TEST(RegressorOptionReader, WrongTypeNamesModelOptionExpectationAndValue) {
  const RegressorOptions o = {{"n", 2.5}, {"x", "fast"}, {"seed", -3}, {"on", 1}, {"colour", "green"}};
  const RegressorOptionReader r("toy", o, kKnown);
  EXPECT_EQ(error_of([&] { r.integer("n", 1, 1); }), "toy: option 'n': expected an int >= 1, got 2.5 (float)");
  EXPECT_NE(error_of([&] { r.real("x", 0.0); }).find("toy: option 'x': expected a finite float"), std::string::npos);
  EXPECT_NE(error_of([&] { r.real("x", 0.0); }).find("got \"fast\" (str)"), std::string::npos);
  EXPECT_EQ(error_of([&] { r.seed("seed", 0); }), "toy: option 'seed': expected an int >= 0 (a seed), got -3 (int)");
  EXPECT_EQ(error_of([&] { r.flag("on", false); }), "toy: option 'on': expected a bool, got 1 (int)");
  EXPECT_EQ(error_of([&] { r.choice("colour", parse_colour, Colour::kRed); }), "toy: option 'colour': no colour 'green'");
  const RegressorOptions number = {{"colour", 1}};
  EXPECT_EQ(error_of([&] { RegressorOptionReader("toy", number, kKnown).choice("colour", parse_colour, Colour::kRed); }),
            "toy: option 'colour': expected a str, got 1 (int)");
  const RegressorOptions low = {{"n", 0}, {"on", true}};
  EXPECT_EQ(error_of([&] { RegressorOptionReader("toy", low, kKnown).integer("n", 1, 1); }),
            "toy: option 'n': expected an int >= 1, got 0 (int)");
  // A bool is not an int, and NaN is not a real number.
  EXPECT_NE(error_of([&] { RegressorOptionReader("toy", low, kKnown).integer("on", 1, 0); }), "");
  const RegressorOptions nan = {{"x", std::nan("")}};
  EXPECT_NE(error_of([&] { RegressorOptionReader("toy", nan, kKnown).real("x", 0.0); }), "");
}

TEST(RegressorOptionReader, UnknownNamesAreListedWithTheKnownOnes) {
  const RegressorOptions o = {{"colur", "red"}};
  EXPECT_EQ(error_of([&] { RegressorOptionReader("toy", o, kKnown); }),
            "toy: unknown option 'colur'; known: n, x, seed, on, colour");
}

TEST(RegressorOption, TypeNamesAndValuesAsErrorsShowThem) {
  EXPECT_EQ(option_type_name(RegressorOption(true)), "bool");
  EXPECT_EQ(option_type_name(RegressorOption(std::int64_t{3})), "int");
  EXPECT_EQ(option_type_name(RegressorOption(0.5)), "float");
  EXPECT_EQ(option_type_name(RegressorOption(std::string("a"))), "str");
  EXPECT_EQ(option_to_string(RegressorOption(0.1)), "0.10000000000000001");
  EXPECT_EQ(option_to_string(RegressorOption(false)), "false");
}

TEST(RegressorOptionReader, AListOfRealsHasItsSizeAndRange) {
  const RegressorOptions o{{"ls", std::vector<double>{0.5, 2.0}}, {"bad", std::vector<double>{1.0, -1.0}},
                           {"scalar", 2.0}};
  const RegressorOptionReader r("m", o, {"ls", "bad", "scalar", "absent"});
  ASSERT_NE(r.reals("ls", 2, true), nullptr);
  EXPECT_EQ(*r.reals("ls", 2, true), (std::vector<double>{0.5, 2.0}));
  EXPECT_EQ(r.reals("absent", 2, true), nullptr);
  EXPECT_TRUE(r.has("ls"));
  EXPECT_FALSE(r.has("absent"));
  EXPECT_EQ(error_of([&] { r.reals("ls", 3, true); }),
            "m: option 'ls': expected a list of 3 finite reals > 0, got [0.5, 2] (list)");
  EXPECT_EQ(error_of([&] { r.reals("bad", 2, true); }),
            "m: option 'bad': expected a list of 2 finite reals > 0, got [1, -1] (list)");
  EXPECT_NE(r.reals("bad", 2, false), nullptr);
  EXPECT_EQ(error_of([&] { r.reals("scalar", 2, true); }),
            "m: option 'scalar': expected a list of 2 finite reals > 0, got 2 (float)");
  EXPECT_EQ(error_of([&] { r.real("ls", 1.0); }).rfind("m: option 'ls': expected a finite float", 0), 0u);
}

}  // namespace
}  // namespace myoctl
