// report.html in a real browser: a short A + B batch writes it; headless Chromium (Debian's
// `chromium`, installed by tools/install-deps.sh) opens it. Checked: no console or page errors,
// every image loaded (naturalWidth > 0), the tables present (thesis layout with Tables I and II
// beside A and B, success, trials with links, provenance), and a screenshot that is not blank.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "temp_dir.hpp"

namespace {

namespace fs = std::filesystem;

int shell(const std::string& cmd) {
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Injected into a copy of the report, first thing in <head>: collects page errors and failed
// resources, and after `load` writes what it found into the DOM (read back with --dump-dom).
const char kCheckScript[] = R"(<script>
window.__errors = [];
window.addEventListener('error', e => window.__errors.push((e.message || 'resource failed: ' +
  (e.target && (e.target.src || e.target.href)))), true);
const coopErr = console.error;
console.error = (...a) => { window.__errors.push('console.error: ' + a.join(' ')); coopErr(...a); };
window.addEventListener('load', () => {
  const imgs = [...document.images];
  const zero = imgs.filter(i => !(i.naturalWidth > 0)).map(i => i.getAttribute('src'));
  const tables = [...document.querySelectorAll('table[id]')].map(t => t.id + ':' + t.rows.length);
  const out = 'COOPCHECK ' + 'images=' + imgs.length + ' zero=[' + zero.join(' ') + '] tables=[' +
    tables.join(' ') + '] errors=[' + window.__errors.join(' | ') + '] links=' +
    document.querySelectorAll('#trials a').length;
  const pre = document.createElement('pre');
  pre.textContent = out;
  document.body.appendChild(pre);
});
</script>)";

TEST(Report, OpensInHeadlessChromiumWithEveryImageAndTable) {
  ASSERT_EQ(shell("command -v chromium >/dev/null"), 0)
      << "chromium is missing: tools/install-deps.sh installs it";
  const coop::test_support::TempDir tmp;
  const fs::path dir = tmp.path();
  const fs::path out = dir / "results";
#ifdef COOP_TEST_UNDER_SANITIZERS
  const std::string trials = "--trials 1 --set experiment.time_limit_s=20";  // whole ones: minutes
#else
  const std::string trials = "--trials 2";
#endif
  const int rc = shell(std::string(COOP_EXE) + " batch scenarios/exp_a.yaml scenarios/exp_b.yaml " +
                       trials + " -j 2 --timelapse-trials 1 --no-progress --out " + out.string() +
                       " >" + (dir / "batch.txt").string() + " 2>&1");
  ASSERT_LE(rc, 1) << slurp(dir / "batch.txt");
  const fs::path report = out / "report.html";
  ASSERT_TRUE(fs::exists(report));

  const std::string html = slurp(report);
  EXPECT_EQ(html.find("http://"), std::string::npos) << "the report must fetch nothing";
  EXPECT_EQ(html.find("https://"), std::string::npos) << "the report must fetch nothing";
  std::string check = html;
  check.insert(check.find("<head>") + 6, kCheckScript);
  std::ofstream(out / "report_check.html") << check;

  const std::string chromium =
      "cd " + dir.string() + " && chromium --headless --no-sandbox --disable-gpu ";
  ASSERT_EQ(shell(chromium + "--enable-logging=stderr --v=0 --dump-dom file://" +
                  (out / "report_check.html").string() + " >dom.html 2>chromium.txt"),
            0)
      << slurp(dir / "chromium.txt");
  const std::string dom = slurp(dir / "dom.html"), log = slurp(dir / "chromium.txt");
  const std::size_t at = dom.rfind("COOPCHECK images=");  // the last: not the script's own text
  ASSERT_NE(at, std::string::npos) << "the check did not run:\n" << log;
  const std::string found = dom.substr(at, dom.find("</pre>", at) - at);
  EXPECT_NE(found.find("zero=[]"), std::string::npos) << "images that did not load: " << found;
  EXPECT_NE(found.find("errors=[]"), std::string::npos) << found;
  EXPECT_EQ(found.find("images=0 "), std::string::npos) << found;
  for (const char* table : {"summary:", "success:", "trials:", "provenance:"})
    EXPECT_NE(found.find(table), std::string::npos) << table << " missing: " << found;
  EXPECT_EQ(found.find("links=0"), std::string::npos) << "no links in the trial table: " << found;
  for (const char* bad : {"Uncaught", "Failed to load resource", "ERR_FILE_NOT_FOUND"})
    EXPECT_EQ(log.find(bad), std::string::npos) << bad << " in Chromium's log:\n" << log;
  // Thesis Tables I and II beside A and B, the command, the version, the scenario files.
  for (const char* text : {"thesis Table I mean", "thesis Table II SD", "167.14", "141.57",
                           "exp_a.yaml", "arena1.yaml", "git describe", "coop batch"})
    EXPECT_NE(html.find(text), std::string::npos) << text;

  const fs::path shot = dir / "report.png";
  ASSERT_EQ(shell(chromium + "--window-size=1280,2000 --screenshot=" + shot.string() + " file://" +
                  report.string() + " >>chromium.txt 2>&1"),
            0)
      << slurp(dir / "chromium.txt");
  const cv::Mat img = cv::imread(shot.string(), cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(img.empty()) << "no screenshot";
  EXPECT_EQ(img.cols, 1280);
  cv::Mat non_white;
  cv::compare(img, 245, non_white, cv::CMP_LT);
  const double inked = cv::countNonZero(non_white) / static_cast<double>(img.total());
  EXPECT_GT(inked, 0.05) << "the screenshot is (nearly) blank: " << shot;
  cv::Scalar mean, sd;
  cv::meanStdDev(img, mean, sd);
  EXPECT_GT(sd[0], 10.0) << "the screenshot has no contrast: " << shot;
  std::printf("report screenshot: %s (%.1f %% of pixels inked)\n", shot.c_str(), 100 * inked);
}

}  // namespace
