// scene_differences: every key whose value differs between two scene texts, down to the leaves.
#include <catch2/catch.hpp>

#include "tribomc/io/scene_diff.hpp"
#include "tribomc/model/errors.hpp"

using namespace tribomc;

TEST_CASE("Scene differences name every differing leaf key with both values", "[io][scene_diff]") {
    const char* a = "[model]\nk = 0.987\neps = 0.01\n[outputs]\ngrid = { start = 0.0, stop = 40.0, points = 41 }\n"
                    "series = [\"p\", \"theta\"]\n[uncertain.kw]\ndistribution = \"lognormal\"\nsigma = 0.4\n";
    const char* b = "[model]\neps = 0.01\nk = 0.95\n[outputs]\ngrid = { start = 0.0, stop = 40.0, points = 81 }\n"
                    "series = [\"p\"]\n[uncertain.kw]\ndistribution = \"lognormal\"\n[design]\nsamples = 64\n";
    const auto d = io::scene_differences(a, b);
    REQUIRE(d.size() == 5);
    CHECK(d[0].key == "design.samples");
    CHECK((d[0].left == "(not set)" && d[0].right == "64"));
    CHECK((d[1].key == "model.k" && d[1].left == "0.987" && d[1].right == "0.95"));
    CHECK((d[2].key == "outputs.grid.points" && d[2].left == "41" && d[2].right == "81"));
    CHECK((d[3].key == "outputs.series" && d[3].left == "[\"p\", \"theta\"]" && d[3].right == "[\"p\"]"));
    CHECK((d[4].key == "uncertain.kw.sigma" && d[4].left == "0.4" && d[4].right == "(not set)"));
    CHECK(io::describe_differences({d[1]}, "file") == "model.k = 0.95 (file: 0.987)");
    CHECK(io::scene_differences(a, a).empty());
    CHECK_THROWS_AS(io::scene_differences("[model", b), ConfigError);
}
