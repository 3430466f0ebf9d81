// SPDX-License-Identifier: GPL-3.0-or-later
// The outline and hatched-layer pages in a real browser (Debian's chromium, headless): each
// loads without a console error, #N opens layer N, the slider and the ] key change the layer, the
// wheel zooms and 0 resets. A probe page holds the page in a frame, acts on it as a user would and
// writes what it saw into its own DOM, which chromium --dump-dom prints.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_run.h"
#include "test_paths.h"

namespace hatch3d {
namespace {

const char* kProbe = R"(<!DOCTYPE html><html><body><iframe id="f" src="PAGE#5" width="800" height="600"></iframe>
<pre id="out">waiting</pre>
<script>
const f = document.getElementById('f');
f.addEventListener('load', () => {
  const d = f.contentDocument, w = f.contentWindow;
  const shown = () => {
    const l = [...d.querySelectorAll('.layer')].filter(x => !x.hidden);
    return l.length === 1 ? l[0].dataset.index : 'shown: ' + l.length;
  };
  const r = {hash_layer: shown()};
  const slider = d.getElementById('slider');
  slider.value = 2;
  slider.dispatchEvent(new w.Event('input'));
  r.slider_layer = shown();
  r.slider_hash = w.location.hash;
  const main = d.querySelector('main');
  main.dispatchEvent(new w.WheelEvent('wheel', {deltaY: -600, clientX: 400, clientY: 300, bubbles: true, cancelable: true}));
  r.zoom = Number(main.dataset.zoom);
  w.dispatchEvent(new w.KeyboardEvent('keydown', {key: '0'}));
  r.reset = Number(main.dataset.zoom);
  w.dispatchEvent(new w.KeyboardEvent('keydown', {key: ']'}));
  r.key_layer = shown();
  document.getElementById('out').textContent = JSON.stringify(r);
});
</script></body></html>
)";

bool chromium_available() { return std::filesystem::exists("/usr/bin/chromium"); }

// What the probe saw of `page` (beside it in `dir`), and chromium's console lines.
nlohmann::json probe(const std::string& dir, const std::string& page, std::string& console) {
  std::string html = kProbe;
  html.replace(html.find("PAGE"), 4, page);
  const std::string probe_path = dir + "/probe_" + page;
  std::ofstream(probe_path) << html;
  const std::string out = probe_path + ".dom", err = probe_path + ".err";
  // As the machine's notes say Chromium runs here: headless, no sandbox (root), nothing fetched.
  const std::string command =
      "timeout 120 /usr/bin/chromium --headless --no-sandbox --disable-gpu --disable-quic --no-first-run "
      "--disable-background-networking --disable-component-update --disable-sync --user-data-dir=" +
      test::quoted(dir + "/profile_" + page) + " --allow-file-access-from-files --enable-logging=stderr --v=0 "
      "--virtual-time-budget=5000 --dump-dom " + test::quoted("file://" + probe_path) + " > " + test::quoted(out) + " 2> " +
      test::quoted(err);
  EXPECT_EQ(std::system(command.c_str()), 0) << test::slurp(err);
  const std::string dom = test::slurp(out), log = test::slurp(err);
  console.clear();
  for (std::size_t at = log.find(":CONSOLE"); at != std::string::npos; at = log.find(":CONSOLE", at + 1))
    console += log.substr(at, log.find('\n', at) - at) + "\n";
  const std::size_t start = dom.find("<pre id=\"out\">");
  if (start == std::string::npos) return nlohmann::json::object();
  const std::size_t from = start + 14, to = dom.find("</pre>", from);
  const std::string text = dom.substr(from, to - from);
  if (text.empty() || text[0] != '{') return nlohmann::json::object();
  return nlohmann::json::parse(text);
}

TEST(PagesInABrowser, OutlinesAndHatchedLayersOpenZoomPanAndChangeLayer) {
  if (!chromium_available()) {
    const char* allow = std::getenv("HATCH3D_ALLOW_NO_CHROMIUM");
    if (allow && std::string(allow) == "1") GTEST_SKIP() << "chromium not found (allowed)";
    FAIL() << "/usr/bin/chromium not found: run scripts/setup (it installs Debian's chromium), or set "
              "HATCH3D_ALLOW_NO_CHROMIUM=1 to skip";
  }
  const std::string dir = test::out_dir();
  std::filesystem::create_directories(dir);
  const std::string cube = test::quoted(test::project_data("samples/cube/cube.obj"));
  const std::string layers = " --set layer_height=0.3 --set first_layer_height=0.3 -q";
  ASSERT_EQ(test::run_cli("slice-outlines " + cube + " -o " + test::quoted(dir) + layers).code, 0);
  ASSERT_EQ(test::run_cli("hatch-outlines " + cube + " -o " + test::quoted(dir) + layers).code, 0);
  for (const std::string page : {"outlines.html", "hatched.html"}) {
    std::string console;
    const nlohmann::json r = probe(dir, page, console);
    ASSERT_TRUE(r.contains("hash_layer")) << page << ": the probe saw nothing; console:\n" << console;
    EXPECT_EQ(console, "") << page << ": console messages";
    EXPECT_EQ(r["hash_layer"], "5") << page << ": #5 should open layer 5";
    EXPECT_EQ(r["slider_layer"], "2") << page;
    EXPECT_EQ(r["slider_hash"], "#2") << page << ": the address follows the slider";
    EXPECT_GT(r["zoom"].get<double>(), 2.0) << page << ": the wheel zooms in";
    EXPECT_EQ(r["reset"].get<double>(), 1.0) << page << ": 0 resets the view";
    EXPECT_EQ(r["key_layer"], "3") << page << ": ] shows the next layer";
  }
}

}  // namespace
}  // namespace hatch3d
