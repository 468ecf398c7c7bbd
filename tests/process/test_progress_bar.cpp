// visatec::ProgressBar: the line it draws, silence off a terminal, the end.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdio>
#include <string>

#include "visatec/engine/progress_bar.hpp"

using visatec::ProgressBar;

namespace {

std::string contents(std::FILE* file) {
  std::fflush(file);
  std::rewind(file);
  std::string text;
  for (int c; (c = std::fgetc(file)) != EOF;) text += char(c);
  return text;
}

}  // namespace

TEST_CASE("the progress line shows the fraction as cells, counts, percent and the time left", "[progress]") {
  CHECK(ProgressBar::line("render", 5, 10, 4.0, 10) == "render [#####.....] 5/10  50%  4.0 s, 4 s left");
  CHECK(ProgressBar::line("render", 0, 3, 0.0, 6) == "render [......] 0/3   0%  0.0 s");
  CHECK(ProgressBar::line("render", 3, 3, 2.5, 6) == "render [######] 3/3 100%  2.5 s");
  // Nothing to do counts as done; more than the total is capped.
  CHECK(ProgressBar::line("x", 0, 0, 0.0, 4) == "x [####] 0/0 100%  0.0 s");
  CHECK(ProgressBar::line("x", 5, 4, 1.0, 4).find("[####]") != std::string::npos);
}

TEST_CASE("a progress bar off a terminal writes nothing; forced, it ends at the total with a newline", "[progress]") {
  std::FILE* file = std::tmpfile();
  REQUIRE(file);
  {
    ProgressBar bar("quiet", file);  // a file is no terminal
    CHECK_FALSE(bar.enabled());
    bar.update(1, 2);
  }
  CHECK(contents(file).empty());
  {
    ProgressBar bar("forced", file, false);
    for (std::size_t i = 0; i <= 4; ++i) bar.update(i, 4);
    bar.finish();
    bar.update(4, 4);  // after finish: ignored
  }
  const std::string text = contents(file);
  CHECK(text.find("forced [") != std::string::npos);
  CHECK(text.rfind("4/4 100%") != std::string::npos);
  CHECK(text.back() == '\n');
  CHECK(std::count(text.begin(), text.end(), '\n') == 1);
  std::fclose(file);
}
