// The editor driven as an artist drives it: real mouse and keyboard events (xdotool) into the
// real program on a virtual X server, screenshots of the screen (ImageMagick's import) read
// back, and the files it saved checked. Coordinates are those of the fixed layout at 1280x720.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <thread>

#include "screenshot_checks.h"
#include "standee/authoring/document/atomic_file.h"
#include "standee/authoring/import/zip_archive.h"
#include "standee/runtime/file_io.h"
#include "standee/runtime/image.h"
#include "standee/runtime/project_json.h"
#include "test_support.h"

namespace standee {
namespace {

const std::filesystem::path kEditor = test::binaryDir() / "app" / "standee";

void sleepMs(int ms) { std::this_thread::sleep_for(std::chrono::milliseconds(ms)); }

/// Waits up to `ms` for `condition` (the editor works at its own pace on a loaded machine).
bool waitFor(const std::function<bool()>& condition, int ms) {
  for (int waited = 0; waited < ms; waited += 100) {
    if (condition()) return true;
    sleepMs(100);
  }
  return condition();
}

pid_t spawn(const std::vector<std::string>& argv, const std::vector<std::string>& env) {
  const pid_t pid = fork();
  if (pid == 0) {
    for (const auto& e : env) putenv(const_cast<char*>(e.c_str()));
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    const int devnull = ::open("/dev/null", O_WRONLY);
    if (devnull >= 0) dup2(devnull, 1);
    execvp(args[0], args.data());
    _exit(127);
  }
  return pid;
}

bool running(pid_t pid) { return waitpid(pid, nullptr, WNOHANG) == 0; }

// A virtual screen, the editor on it, and the means to act on it.
class Session {
 public:
  explicit Session(const test::TempDir& home) : home_(home) {
    for (int n = 140 + static_cast<int>(getpid() % 200);; ++n) {
      if (!std::filesystem::exists("/tmp/.X" + std::to_string(n) + "-lock")) {
        display_ = ":" + std::to_string(n);
        break;
      }
    }
    xvfb_ = spawn({"Xvfb", display_, "-screen", "0", "1280x720x24", "-nolisten", "tcp"}, {});
    // Up to 30 s: on a loaded machine (the sanitizer build's GUI tests) Xvfb took longer than 5 s
    // to open its socket, and the editor then found no display.
    for (int i = 0; i < 600 && !std::filesystem::exists("/tmp/.X11-unix/X" + display_.substr(1)); ++i) sleepMs(50);
  }
  ~Session() {
    if (editor_ > 0 && running(editor_)) {
      kill(editor_, SIGKILL);
      waitpid(editor_, nullptr, 0);
    }
    kill(xvfb_, SIGTERM);
    waitpid(xvfb_, nullptr, 0);
  }

  void startEditor(const std::string& args, std::vector<std::string> extraEnvironment = {}) {
    std::vector<std::string> argv = {kEditor.string(), "--size", "1280x720"};
    std::istringstream words(args);
    for (std::string w; words >> w;) argv.push_back(w);
    std::vector<std::string> env = {"DISPLAY=" + display_, "HOME=" + home_.path().string(),
                                    "XDG_CONFIG_HOME=" + (home_ / "config").string(),
                                    "XDG_STATE_HOME=" + (home_ / "state").string()};
    env.insert(env.end(), extraEnvironment.begin(), extraEnvironment.end());
    editor_ = spawn(argv, env);
    // Wait for the window.
    for (int i = 0; i < 200; ++i) {
      if (xdotool("search --name Standee").exitCode == 0) break;
      sleepMs(100);
    }
    sleepMs(800);
  }
  bool editorRunning() const { return editor_ > 0 && running(editor_); }
  void crashEditor() {
    kill(editor_, SIGKILL);
    waitpid(editor_, nullptr, 0);
    editor_ = -1;
  }
  /// Waits for the editor to exit by itself; returns its exit status or -1 on timeout.
  int waitForExit(int ms) {
    for (int waited = 0; waited < ms; waited += 50) {
      int status = 0;
      if (waitpid(editor_, &status, WNOHANG) == editor_) {
        editor_ = -1;
        return WIFEXITED(status) ? WEXITSTATUS(status) : -2;
      }
      sleepMs(50);
    }
    return -1;
  }

  test::RunResult xdotool(const std::string& args) const {
    return test::run("DISPLAY=" + display_ + " xdotool " + args);
  }
  void click(int x, int y) {
    xdotool("mousemove " + std::to_string(x) + " " + std::to_string(y));
    sleepMs(150);
    xdotool("click 1");
    sleepMs(250);
  }
  /// Press, move in steps (one frame each), release: a drag the editor sees as one gesture.
  /// `holdMs`: how long the button stays down at the end (a slow frame then still sees the mouse
  /// at the end point before the release).
  void drag(int x0, int y0, int x1, int y1, int steps = 12, int holdMs = 0) {
    xdotool("mousemove " + std::to_string(x0) + " " + std::to_string(y0));
    sleepMs(150);
    xdotool("mousedown 1");
    sleepMs(120);
    for (int i = 1; i <= steps; ++i) {
      xdotool("mousemove " + std::to_string(x0 + (x1 - x0) * i / steps) + " " +
              std::to_string(y0 + (y1 - y0) * i / steps));
      sleepMs(60);
    }
    sleepMs(holdMs);
    xdotool("mouseup 1");
    sleepMs(300);
  }
  /// Two clicks 120 ms apart, inside Dear ImGui's double-click time (0.3 s).
  void doubleClick(int x, int y) {
    xdotool("mousemove " + std::to_string(x) + " " + std::to_string(y));
    sleepMs(150);
    xdotool("click --repeat 2 --delay 120 1");
    sleepMs(300);
  }
  /// Presses a chord ("ctrl+shift+s") and holds it for a while, as a person does.
  void key(const std::string& chord) {
    xdotool("keydown " + chord);
    sleepMs(120);
    xdotool("keyup " + chord);
    sleepMs(300);
  }
  /// Ctrl+click: turns an ImGui drag field into a text field.
  void ctrlClick(int x, int y) {
    xdotool("mousemove " + std::to_string(x) + " " + std::to_string(y));
    sleepMs(150);
    xdotool("keydown ctrl");
    sleepMs(100);
    xdotool("click 1");
    sleepMs(100);
    xdotool("keyup ctrl");
    sleepMs(300);
  }
  void type(const std::string& text) {
    xdotool("type --delay 60 '" + text + "'");
    sleepMs(300);
  }
  Image screenshot(const std::string& name) {
    sleepMs(300);
    // Kept in the build folder for looking at (and attaching to notes) after the run.
    const auto folder = test::binaryDir() / "e2e-screenshots";
    std::filesystem::create_directories(folder);
    const auto file = folder / (name + ".png");
    const auto result = test::run("DISPLAY=" + display_ + " import -window root " + test::quoted(file));
    EXPECT_EQ(result.exitCode, 0) << result.output;
    auto image = loadPng(file);
    EXPECT_TRUE(image.ok()) << name;
    return image.ok() ? *image : Image();
  }

 private:
  const test::TempDir& home_;
  std::string display_;
  pid_t xvfb_ = -1, editor_ = -1;
};

using test::countPixels;
using test::jointRed;
using test::Region;
using test::torsoTeal;

int maskPixels(const Image& mask) {
  int n = 0;
  for (int y = 0; y < mask.height; ++y)
    for (int x = 0; x < mask.width; ++x) n += mask.alpha(x, y) >= 128;
  return n;
}

// Layout at 1280x720 (see ui/src/panels/layout.h): the torso row's front cell in the coverage
// matrix, the left (front) drawing of the canvas pair, the tool buttons, ζ in the inspector.
constexpr int kTorsoFrontX = 136, kTorsoFrontY = 271;
constexpr Region kLeftDrawing{440, 240, 630, 500};
constexpr int kEraserX = 508, kEraserY = 85;
constexpr int kZetaX = 88, kZetaY = 386;
constexpr int kVerticalParallaxX = 18, kVerticalParallaxY = 435;  // the checkbox under ξ
constexpr int kAzimuthBarX0 = 70, kAzimuthBarX1 = 850, kAzimuthBarY = 642;
constexpr Region kPreview{875, 90, 1275, 445};
constexpr int kHeatToggleX = 1205, kHeatToggleY = 79;

TEST(EditorEndToEnd, PaintUndoRedoParameterScrubAndSaveAs) {
  test::TempDir home;
  const auto project = test::sampleCopy(home.path());
  test::seedBuildCache(project);
  const std::string originalMask = test::readText(home / "drawings" / "torso" / "front.joint-front_right.png");
  const auto maskBefore = loadPng(home / "drawings" / "torso" / "front.joint-front_right.png");
  ASSERT_TRUE(maskBefore.ok());
  Session session(home);
  session.startEditor(project.string());
  ASSERT_TRUE(session.editorRunning());
  // The editor builds the copy in the background (the UI stays live); wait for its build folder.
  for (int i = 0; i < 1800 && !std::filesystem::exists(home / "mannequin.build" / "index.json"); ++i) sleepMs(100);
  ASSERT_TRUE(std::filesystem::exists(home / "mannequin.build" / "index.json"));
  sleepMs(1500);  // loading the built character on the build thread

  // Select the torso in the front view.
  session.click(kTorsoFrontX, kTorsoFrontY);
  const Image selected = session.screenshot("1-selected");
  const long long redBefore = countPixels(selected, kLeftDrawing, jointRed);
  EXPECT_GT(redBefore, 20000) << "the torso's joint mask toward front_right, in red";
  EXPECT_GT(countPixels(selected, kLeftDrawing, torsoTeal), 300) << "the torso drawing under it";

  // Erase a band across the joint: one stroke.
  session.click(kEraserX, kEraserY);
  session.drag(450, 310, 620, 310);
  session.drag(450, 400, 620, 400);  // a second stroke: two undo steps
  const Image erased = session.screenshot("2-erased");
  const long long redErased = countPixels(erased, kLeftDrawing, jointRed);
  EXPECT_LT(redErased, redBefore - 1500) << "the band is no longer in the joint";

  // Undo both strokes, redo one.
  session.key("ctrl+z");
  session.key("ctrl+z");
  const Image undone = session.screenshot("3-undone");
  EXPECT_NEAR(static_cast<double>(countPixels(undone, kLeftDrawing, jointRed)), static_cast<double>(redBefore), 200.0);
  session.key("ctrl+shift+z");
  const Image redone = session.screenshot("4-redone");
  const long long redRedone = countPixels(redone, kLeftDrawing, jointRed);
  EXPECT_LT(redRedone, redBefore - 700);
  EXPECT_GT(redRedone, redErased + 300) << "only the first stroke is back";

  // Unsaved strokes are built from a staged copy once the artist pauses: the preview follows.
  EXPECT_TRUE(waitFor(
      [&] { return std::filesystem::exists(home / ".mannequin.editing" / "mannequin.build" / "index.json"); }, 60000))
      << "the staged build of the unsaved mask";
  EXPECT_TRUE(std::filesystem::exists(home / ".mannequin.editing" / "masks" / "drawings" / "torso" /
                                      "front.joint-front_right.png"));

  // ζ typed into its field (Ctrl+click turns the drag field into a text field).
  session.ctrlClick(kZetaX, kZetaY);
  session.key("ctrl+a");
  session.type("2.5");
  session.key("Return");

  // Vertical parallax off, on again, and the second click undone: each click one undo step, so
  // the project is saved with it off.
  session.click(kVerticalParallaxX, kVerticalParallaxY);
  session.click(kVerticalParallaxX, kVerticalParallaxY);
  session.key("ctrl+z");

  // Scrub the azimuth to 100 degrees: the preview shows the character's right side.
  const Image front = session.screenshot("5-front");
  session.click(kAzimuthBarX0 + (kAzimuthBarX1 - kAzimuthBarX0) * 100 / 360, kAzimuthBarY);
  const Image side = session.screenshot("6-side");
  EXPECT_LT(countPixels(side, kPreview, torsoTeal), countPixels(front, kPreview, torsoTeal) * 8 / 10)
      << "seen from the side the torso is narrower";

  // The distortion heat map over the morphs, mid-transition: at 110 degrees, inside the zone from
  // right (90) to rear_right (135) where the parts morph (t about 1/3), mostly green (k near 0).
  session.click(kAzimuthBarX0 + (kAzimuthBarX1 - kAzimuthBarX0) * 110 / 360, kAzimuthBarY);
  const Image morphing = session.screenshot("6a-morphing");
  const auto heatGreen = [](int r, int g, int b) { return g > 150 && r < 140 && b < 120 && g > r + 40; };
  const long long greenBefore = countPixels(morphing, kPreview, heatGreen);
  session.click(kHeatToggleX, kHeatToggleY);
  const Image heat = session.screenshot("6b-heat");
  EXPECT_GT(countPixels(heat, kPreview, heatGreen), greenBefore + 500) << "the k heat map is drawn";
  session.click(kHeatToggleX, kHeatToggleY);

  // Save As a new file: Ctrl+Shift+S, the path, Enter.
  const auto saved = home / "saved" / "hero.json";
  session.key("ctrl+shift+s");
  sleepMs(700);  // the dialog opens with the path field focused
  session.key("ctrl+a");
  session.type(saved.string());
  session.key("Return");
  ASSERT_TRUE(waitFor([&] { return std::filesystem::exists(saved); }, 20000)) << "Save As wrote the project";
  sleepMs(500);
  const Image afterSave = session.screenshot("7-saved");

  // Quit: nothing unsaved, so it closes without asking.
  session.key("ctrl+q");
  EXPECT_EQ(session.waitForExit(5000), 0);

  const auto json = nlohmann::json::parse(test::readText(saved));
  EXPECT_DOUBLE_EQ(json["character"]["zeta"].get<double>(), 2.5);
  EXPECT_EQ(json["character"].value("verticalParallax", true), false) << "off, on, and the second click undone";
  EXPECT_EQ(json["format"]["version"], 3) << "the setting switched off needs project format 3";
  const auto mask = loadPng(saved.parent_path() / "drawings" / "torso" / "front.joint-front_right.png");
  ASSERT_TRUE(mask.ok());
  const int lost = maskPixels(*maskBefore) - maskPixels(*mask);
  EXPECT_GT(lost, 300) << "the redone stroke is in the saved mask";
  EXPECT_LT(lost, 4000) << "the undone stroke is not";
  EXPECT_EQ(test::readText(home / "drawings" / "torso" / "front.joint-front_right.png"), originalMask)
      << "the original project's mask is untouched";
  EXPECT_TRUE(std::filesystem::exists(saved.parent_path() / "drawings" / "torso" / "front.png"))
      << "Save As copied the drawings";
  EXPECT_FALSE(std::filesystem::exists(home / "state" / "standee")) << "no recovery file after a clean exit";
  EXPECT_FALSE(std::filesystem::exists(home / ".mannequin.editing")) << "the staged copy of the edits is removed";
}

// On a desktop with zenity, File > Open shows the desktop's dialog (a stand-in zenity here, which
// answers with another project) instead of the built-in one, and the editor opens what it chose.
TEST(EditorEndToEnd, OpenUsesTheDesktopsFileDialogWhenThereIsOne) {
  test::TempDir home;
  std::filesystem::create_directories(home / "first");
  std::filesystem::create_directories(home / "second");
  const auto first = test::sampleCopy(home / "first", 3);
  const auto second = test::sampleCopy(home / "second", 3, "other.json");
  std::filesystem::create_directories(home / "bin");
  test::writeText(home / "bin" / "zenity",
                  "#!/bin/sh\necho \"$@\" > '" + (home / "asked").string() + "'\necho '" + second.string() + "'\n");
  std::filesystem::permissions(home / "bin" / "zenity", std::filesystem::perms::owner_all);
  Session session(home);
  session.startEditor(first.string(),
                      {"XDG_CURRENT_DESKTOP=GNOME", "PATH=" + (home / "bin").string() + ":" + std::getenv("PATH")});
  ASSERT_TRUE(session.editorRunning());
  session.key("ctrl+o");
  EXPECT_TRUE(waitFor([&] { return session.xdotool("search --name 'other.json'").exitCode == 0; }, 15000))
      << "the project the dialog chose is open";
  EXPECT_NE(test::readText(home / "asked").find("--file-filter=Standee project | *.json"), std::string::npos);
}

TEST(EditorEndToEnd, AfterACrashTheAutosaveIsOfferedAndRestored) {
  test::TempDir home;
  const auto project = test::sampleCopy(home.path());
  test::seedBuildCache(project);
  const std::string onDisk = test::readText(project);
  {
    Session session(home);
    session.startEditor(project.string() + " --autosave-seconds 1");
    session.ctrlClick(kZetaX, kZetaY);
    session.key("ctrl+a");
    session.type("3.25");
    session.key("Return");
    auto written = project;
    written += ".recovery.json";
    // The autosave runs every second while there are unsaved changes: wait for the one with the
    // whole value (an earlier one may hold "3.2", typed a moment before).
    waitFor([&] { return test::readText(written).find("3.25") != std::string::npos; }, 10000);
    session.crashEditor();
  }
  auto recovery = project;
  recovery += ".recovery.json";
  ASSERT_TRUE(std::filesystem::exists(recovery)) << "the autosave was written before the crash";
  EXPECT_EQ(test::readText(project), onDisk) << "the autosave never touches the project file";

  Session session(home);
  session.startEditor(project.string());
  sleepMs(1500);
  const Image offered = session.screenshot("8-offer");
  (void)offered;
  session.key("r");  // Restore
  sleepMs(800);
  // The restored document is unsaved (title marked), and saving writes the autosaved value.
  session.key("ctrl+s");
  waitFor([&] { return !std::filesystem::exists(recovery); }, 10000);
  const auto json = nlohmann::json::parse(test::readText(project));
  EXPECT_DOUBLE_EQ(json["character"]["zeta"].get<double>(), 3.25);
  EXPECT_FALSE(std::filesystem::exists(recovery)) << "saving removes the recovery file";
  session.key("ctrl+q");
  EXPECT_EQ(session.waitForExit(5000), 0);
}

// An OpenRaster file of three mannequin parts as Krita lays one out: a group per part, a layer
// per view at its canvas offset. `headDrop` moves the head down that many pixels in every view.
void writeMannequinOra(const std::filesystem::path& file, int headDrop) {
  auto mannequin = loadProject(test::mannequinProject());
  ASSERT_TRUE(mannequin.ok());
  const auto folder = test::mannequinProject().parent_path();
  std::vector<std::pair<std::string, std::vector<std::uint8_t>>> files = {
      {"mimetype", {'i', 'm', 'a', 'g', 'e', '/', 'o', 'p', 'e', 'n', 'r', 'a', 's', 't', 'e', 'r'}}};
  std::string stack = "<?xml version=\"1.0\"?><image w=\"" + std::to_string(mannequin->project.canvasWidth) +
                      "\" h=\"" + std::to_string(mannequin->project.canvasHeight) + "\"><stack>";
  for (const char* name : {"head", "torso", "pelvis"}) {
    const Part* part = mannequin->project.findPart(name);
    ASSERT_NE(part, nullptr);
    stack += "<stack name=\"" + std::string(name) + "\">";
    for (View v : kAllViews) {
      const PartView& pv = part->view(v);
      if (pv.absent) continue;
      const std::string src = "data/" + std::string(name) + "-" + std::string(viewName(v)) + ".png";
      auto bytes = readFileBytes(folder / pv.drawing, 1 << 24);
      ASSERT_TRUE(bytes.ok());
      files.emplace_back(src, *bytes);
      const int drop = std::string(name) == "head" ? headDrop : 0;
      stack += "<layer name=\"" + std::string(viewName(v)) + "\" src=\"" + src + "\" x=\"" +
               std::to_string(static_cast<int>(pv.placement.x)) + "\" y=\"" +
               std::to_string(static_cast<int>(pv.placement.y) + drop) + "\"/>";
    }
    stack += "</stack>";
  }
  stack += "</stack></image>";
  files.emplace_back("stack.xml", std::vector<std::uint8_t>(stack.begin(), stack.end()));
  const auto zip = authoring::writeStoredZip(files);
  std::filesystem::create_directories(file.parent_path());
  test::writeText(file, std::string(zip.begin(), zip.end()));
}

double headFrontY(const std::filesystem::path& project) {
  auto loaded = loadProject(project);
  if (!loaded.ok()) return -1;
  const Part* head = loaded->project.findPart("head");
  return head ? head->view(View::Front).placement.y : -1;
}

// Layout at 1280x720: the problems panel (under the preview) and the coverage matrix's torso row.
constexpr Region kProblems{872, 476, 1280, 624};
constexpr Region kTorsoRow{kTorsoFrontX - 14, 259, 420, 284};  // its view cells
// The problems panel's text colours: errors and cross-fades, warnings.
bool problemRed(int r, int g, int b) { return test::near(r, g, b, 255, 128, 102, 60); }
bool warningAmber(int r, int g, int b) { return test::near(r, g, b, 255, 204, 102, 60); }
bool highlightWhite(int r, int g, int b) { return r > 245 && g > 245 && b > 245; }

/// The y of the middle of every panel row with text of the colour class, top to bottom.
std::vector<int> rowsOf(const Image& image, Region r, const std::function<bool(int, int, int)>& colour) {
  std::vector<int> rows;
  int first = -1;
  for (int y = r.y0; y <= r.y1; ++y) {
    const bool text = y < r.y1 && countPixels(image, {r.x0, y, r.x1, y + 1}, colour) >= 3;
    if (text && first < 0) first = y;
    if (!text && first >= 0) {
      rows.push_back((first + y - 1) / 2);
      first = -1;
    }
  }
  return rows;
}

TEST(EditorEndToEnd, TheProblemsPanelListsEveryBuildWarningAndCrossFadeAndSelectsItsDrawing) {
  test::TempDir home;
  // Six parts of the sample (head .. torso), with the torso's painted joint mask of the right view
  // toward rear_right erased: the mesh reports an empty joint region and that transition falls
  // back to a cross-fade. Built by standee-cli first (which --strict refuses): the editor then
  // only reads the build folder, and must still show the drawing's region warning.
  const auto project = test::sampleCopy(home.path(), 6, "six.json");
  const auto maskFile = home / "drawings" / "torso" / "right.joint-rear_right.png";
  auto mask = loadPng(maskFile);
  ASSERT_TRUE(mask.ok());
  for (std::size_t i = 3; i < mask->rgba.size(); i += 4) mask->rgba[i] = 0;
  ASSERT_TRUE(authoring::writeFileAtomic(maskFile, encodePng(*mask)).ok());
  const auto cli = test::run(test::quoted(test::binaryDir() / "app" / "standee-cli") + " build " +
                             test::quoted(project) + " --strict");
  ASSERT_EQ(cli.exitCode, 3) << cli.output;
  ASSERT_TRUE(cli.output.find("warning: torso/right: transition to rear_right: no certified morph") !=
              std::string::npos)
      << cli.output;
  // What the build reported: each cross-fade and each other warning is one line of the panel.
  std::size_t crossFades = 0, warnings = 0;
  std::istringstream lines(cli.output);
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("warning: ", 0) != 0) continue;
    ++(line.find(": no certified morph, a cross-fade: ") != std::string::npos ? crossFades : warnings);
  }

  Session session(home);
  session.startEditor(project.string() + " --wait-build");
  ASSERT_TRUE(session.editorRunning());
  // (On a loaded machine the first frames may come late: look until the warnings are there.)
  Image listed = session.screenshot("problems-1-listed");
  for (int i = 0; i < 30 && rowsOf(listed, kProblems, warningAmber).empty(); ++i) {
    sleepMs(300);
    listed = session.screenshot("problems-1-listed");
  }
  // Errors and cross-fades first (red), then every drawing's region warnings in drawing order
  // (amber): the sample's own two (eyes) and the torso's, last.
  const std::vector<int> crossFadeRows = rowsOf(listed, kProblems, problemRed);
  const std::vector<int> warningRows = rowsOf(listed, kProblems, warningAmber);
  EXPECT_EQ(crossFadeRows.size(), crossFades) << "every cross-fade, in red (problems-1-listed.png)";
  ASSERT_EQ(warningRows.size(), warnings) << "every warning, in amber (problems-1-listed.png)";
  ASSERT_GE(warningRows.size(), 1u);
  EXPECT_TRUE(crossFadeRows.empty() || crossFadeRows.back() < warningRows.front())
      << "cross-fades are listed before the warnings";
  // The head (part 0, front) is selected at the start: no torso in the canvas, no highlight in
  // the torso's row of the coverage matrix.
  const long long tealBefore = countPixels(listed, kLeftDrawing, torsoTeal);
  const long long whiteBefore = countPixels(listed, kTorsoRow, highlightWhite);

  // Clicking the torso's warning selects the torso in its right view.
  session.click(kProblems.x0 + 60, warningRows.back());
  session.xdotool("mousemove 640 700");  // away from the panels: no tooltip over the screenshot
  Image selected = session.screenshot("problems-2-selected");
  for (int i = 0; i < 10 && countPixels(selected, kLeftDrawing, torsoTeal) <= tealBefore + 300; ++i) {
    sleepMs(300);
    selected = session.screenshot("problems-2-selected");
  }
  EXPECT_GT(countPixels(selected, kLeftDrawing, torsoTeal), tealBefore + 300)
      << "the canvas shows the torso (problems-2-selected.png)";
  EXPECT_GT(countPixels(selected, kTorsoRow, highlightWhite), whiteBefore + 40)
      << "the torso's cell is highlighted in the coverage matrix";
  // ... in the right view's column (two cells right of the front's).
  double sumX = 0;
  long long white = 0;
  for (int y = kTorsoRow.y0; y < kTorsoRow.y1; ++y) {
    for (int x = kTorsoRow.x0; x < kTorsoRow.x1; ++x) {
      const std::uint8_t* p = selected.pixel(x, y);
      if (highlightWhite(p[0], p[1], p[2])) {
        sumX += x;
        ++white;
      }
    }
  }
  EXPECT_GT(white > 0 ? sumX / static_cast<double>(white) : 0.0, kTorsoFrontX + 40.0) << "not the front cell";
  session.key("ctrl+q");
  EXPECT_EQ(session.waitForExit(5000), 0);
}

TEST(EditorEndToEnd, ImportAnOpenRasterFileThenReimportChangedArtAsOneUndoStep) {
  test::TempDir home;
  const auto art = home / "art" / "figure.ora";
  const auto changed = home / "art" / "figure-v2.ora";
  writeMannequinOra(art, 0);
  writeMannequinOra(changed, 6);
  const auto project = home / "art" / "figure.json";  // the dialog's default: beside the art
  auto mannequin = loadProject(test::mannequinProject());
  ASSERT_TRUE(mannequin.ok());
  const double originalY = mannequin->project.findPart("head")->view(View::Front).placement.y;

  Session session(home);
  session.startEditor("--import " + art.string());  // as when the file is dropped on the window
  sleepMs(1500);                                    // the preview reads the art after a pause
  const Image preview = session.screenshot("import-preview");
  EXPECT_FALSE(std::filesystem::exists(project)) << "the preview must not write anything";
  session.key("Return");
  ASSERT_TRUE(waitFor([&] { return std::filesystem::exists(project); }, 10000)) << "import wrote no project";
  auto imported = loadProject(project);
  ASSERT_TRUE(imported.ok()) << imported.error().message();
  EXPECT_EQ(imported->project.parts.size(), 3u);
  EXPECT_EQ(headFrontY(project), originalY);
  sleepMs(1500);  // the editor opens the new project and builds it
  const Image opened = session.screenshot("import-opened");

  // Re-import the changed art into the open project, then undo it.
  session.key("ctrl+shift+i");
  session.key("ctrl+a");
  session.type(changed.string());
  sleepMs(1500);
  session.screenshot("reimport-preview");
  session.key("Return");
  sleepMs(800);
  session.screenshot("reimported");
  session.key("Return");  // dismiss the summary
  session.key("ctrl+s");
  ASSERT_TRUE(waitFor([&] { return headFrontY(project) == originalY + 6; }, 8000))
      << "saved head y " << headFrontY(project) << ", expected " << originalY + 6;
  session.key("ctrl+z");
  session.key("ctrl+s");
  EXPECT_TRUE(waitFor([&] { return headFrontY(project) == originalY; }, 8000))
      << "after undo and save the head is at y " << headFrontY(project);
  // The previous drawing files are still there (re-import writes new, content-named files).
  auto after = loadProject(project);
  ASSERT_TRUE(after.ok());
  for (const Part& part : after->project.parts)
    for (const PartView& pv : part.views)
      if (!pv.absent) {
        EXPECT_TRUE(std::filesystem::exists(project.parent_path() / pv.drawing)) << pv.drawing;
      }
  // The dialog was on screen, then the imported character stands in the preview.
  EXPECT_GT(test::differingPixels(preview, opened, {0, 0, preview.width, preview.height}), 10000);
  EXPECT_GT(countPixels(opened, kPreview, torsoTeal), 200);
}

// ---- The clip timeline and the masks of drawing frames -------------------------------------------

// With a clip chosen the orbit bar holds the timeline and is 205 px tall at 1280x720 (orbit_bar.cpp
// and timeline.cpp: padding 8, the azimuth slider 19, its sector marks and labels 10 + 18, the clip
// row 19, 4, the ruler 14, seven channel rows of 15, padding 8), so it starts at y 515 and the
// panels above are shorter than in the tests above. The dopesheet's time runs from x 78 (window x
// + 8 + the 70 px of row labels) to x 1256 (window x + width - 8 - 16).
constexpr int kTimeX0 = 78, kTimeX1 = 1256;
constexpr int kRulerTop = 593, kRulerHeight = 14, kRowHeight = 15;
constexpr int kRotationRow = 2;  // x, y, rotation, scale x, scale y, opacity, drawing
constexpr double kIdleSeconds = 3.0, kIdleFrameRate = 24.0;
// The canvas then: the drawing row's "1" button, and the left drawing of the pair (eye_l front,
// 15x12 px, at zoom 14); its last two columns are outside the frame's joint toward front_right.
constexpr int kDrawing1X = 522, kDrawing1Y = 132;
constexpr Region kLeftEye{430, 243, 640, 411};
constexpr Region kLeftEyeRightEdge{600, 243, 640, 411};
constexpr int kAwayX = 1100, kAwayY = 480;  // the problems panel: no tooltip over what is checked

int timelineX(double seconds) {
  return static_cast<int>(std::lround(kTimeX0 + seconds / kIdleSeconds * (kTimeX1 - kTimeX0)));
}
int rowCentreY(int row) { return kRulerTop + kRulerHeight + kRowHeight * row + kRowHeight / 2; }
bool playheadRed(int r, int g, int b) { return test::near(r, g, b, 255, 90, 70, 40); }
bool selectedKeyWhite(int r, int g, int b) { return r > 235 && g > 235 && b > 235; }
bool keyBlue(int r, int g, int b) { return test::near(r, g, b, 120, 200, 255, 40); }

/// The saved project as JSON (null when it cannot be read or parsed).
nlohmann::json savedJson(const std::filesystem::path& project) {
  try {
    return nlohmann::json::parse(test::readText(project));
  } catch (const nlohmann::json::exception&) {
    return nullptr;
  }
}

/// The keys (time, value) of one channel of a part's track in a view of a clip, as saved; nullopt
/// when the file cannot be read or has no such clip (docs/format.md: clips → tracks → views →
/// channels → [time, value, interpolation?]).
std::optional<std::vector<std::array<double, 2>>> savedKeys(const std::filesystem::path& project,
                                                            const std::string& clip, const std::string& part,
                                                            const std::string& view, const std::string& channel) {
  const nlohmann::json json = savedJson(project);
  if (!json.is_object()) return std::nullopt;
  try {
    for (const auto& c : json.value("clips", nlohmann::json::array())) {
      if (c.value("name", "") != clip) continue;
      std::vector<std::array<double, 2>> keys;
      for (const auto& track : c.value("tracks", nlohmann::json::array())) {
        if (track.value("part", "") != part || !track["views"].contains(view)) continue;
        const auto channels = track["views"][view].value("channels", nlohmann::json::object());
        for (const auto& key : channels.value(channel, nlohmann::json::array()))
          keys.push_back({key.at(0).get<double>(), key.at(1).get<double>()});
      }
      return keys;
    }
  } catch (const nlohmann::json::exception&) {
  }
  return std::nullopt;
}

/// A part's view in the project JSON (null when there is none).
nlohmann::json partViewJson(const nlohmann::json& project, const std::string& part, const std::string& view) {
  if (!project.is_object()) return nullptr;
  for (const auto& p : project.value("parts", nlohmann::json::array()))
    if (p.value("name", "") == part && p.contains("views") && p["views"].contains(view)) return p["views"][view];
  return nullptr;
}

// The animated mannequin (docs/animation.md): keys added, moved, deleted and brought back in the
// timeline, and a mask painted on the eye's blink frame, each with real input; then the saved files.
TEST(EditorEndToEnd, TimelineKeysAndFrameMasksAreCommandsAndSave) {
  test::TempDir home;
  const auto project = test::sampleCopy(home.path());
  test::seedBuildCache(project);
  const std::string cli = test::quoted(test::binaryDir() / "app" / "standee-cli");
  const auto clips = test::run(cli + " mannequin-clips " + test::quoted(project));
  ASSERT_EQ(clips.exitCode, 0) << clips.output;
  const auto built = test::run(cli + " build " + test::quoted(project));  // the editor opens it built
  ASSERT_EQ(built.exitCode, 0) << built.output;

  auto rotationKeys = [&] { return savedKeys(project, "idle", "eye_l", "front", "rotation"); };
  ASSERT_TRUE(rotationKeys().has_value()) << "the animated mannequin has the clip idle";
  ASSERT_TRUE(rotationKeys()->empty()) << "eye_l front has no rotation key in idle to begin with";
  // Frame 1 of eye_l front (the shut eye) and its masks as mannequin-clips propagated them: files
  // named by their content, proposed for review.
  const nlohmann::json eyeFront = partViewJson(savedJson(project), "eye_l", "front");
  ASSERT_TRUE(eyeFront.is_object());
  ASSERT_EQ(eyeFront.value("frames", nlohmann::json::array()).size(), 1u) << eyeFront.dump();
  const nlohmann::json frame = eyeFront["frames"][0];
  const std::string frameDrawing = frame.value("drawing", "");
  const std::string proposal = frame["jointMasks"].value("front_right", "");
  const std::string otherProposal = frame["jointMasks"].value("front_left", "");
  ASSERT_FALSE(proposal.empty()) << frame.dump();
  ASSERT_FALSE(otherProposal.empty()) << frame.dump();
  ASSERT_EQ(frame["proposedJointMasks"], nlohmann::json::array({"front_left", "front_right"})) << frame.dump();
  const std::string proposalBytes = test::readText(home / proposal);
  const std::string otherProposalBytes = test::readText(home / otherProposal);
  const auto proposalMask = loadPng(home / proposal);
  ASSERT_TRUE(proposalMask.ok());
  const std::string drawing0Masks[2] = {test::readText(home / "drawings" / "eye_l" / "front.joint-front_right.png"),
                                        test::readText(home / "drawings" / "eye_l" / "front.joint-front_left.png")};
  ASSERT_FALSE(drawing0Masks[0].empty());
  ASSERT_FALSE(drawing0Masks[1].empty());

  Session session(home);
  session.startEditor(project.string() + " --select eye_l/front --clip idle --time 0 --wait-build");
  ASSERT_TRUE(session.editorRunning());
  const int rotationY = rowCentreY(kRotationRow);
  const int at1 = timelineX(1.0), at2 = timelineX(2.0), atHalf = timelineX(0.5);
  // The pixels of a key diamond (radius 5) in the rotation row at x, and of the playhead in the ruler.
  auto keyPixels = [&](const Image& image, int x, const std::function<bool(int, int, int)>& colour) {
    return countPixels(image, {x - 6, rotationY - 6, x + 7, rotationY + 7}, colour);
  };
  auto anyKeyPixels = [&](const Image& image, int x) {
    return keyPixels(image, x, selectedKeyWhite) + keyPixels(image, x, keyBlue);
  };
  auto playheadPixels = [&](const Image& image, int x) {
    return countPixels(image, {x - 2, kRulerTop, x + 3, kRulerTop + kRulerHeight}, playheadRed);
  };
  auto away = [&] { session.xdotool("mousemove " + std::to_string(kAwayX) + " " + std::to_string(kAwayY)); };
  // Screenshots until `ready` holds (the editor works at its own pace), at most `ms`.
  auto screenUntil = [&](const std::string& name, const std::function<bool(const Image&)>& ready, int ms) {
    Image image = session.screenshot(name);
    for (int waited = 0; !ready(image) && waited < ms; waited += 600) image = session.screenshot(name);
    return image;
  };
  auto saveAndWaitFor = [&](const std::vector<double>& times, const std::string& what) {
    session.key("ctrl+s");
    const bool saved = waitFor(
        [&] {
          const auto keys = rotationKeys();
          if (!keys || keys->size() != times.size()) return false;
          for (std::size_t i = 0; i < times.size(); ++i)
            if (std::abs((*keys)[i][0] - times[i]) > 1e-9 || (*keys)[i][1] != 0.0) return false;
          return true;
        },
        10000);
    std::string got;
    if (const auto keys = rotationKeys())
      for (const auto& k : *keys) got += " [" + std::to_string(k[0]) + ", " + std::to_string(k[1]) + "]";
    EXPECT_TRUE(saved) << what << ": the saved rotation keys of eye_l front in idle are" << got;
  };

  away();
  const Image opened = screenUntil(
      "timeline-1-opened", [&](const Image& image) { return playheadPixels(image, kTimeX0) > 8; }, 30000);
  ASSERT_GT(playheadPixels(opened, kTimeX0), 8) << "the timeline shows clip idle at 0 s (timeline-1-opened.png)";
  EXPECT_EQ(anyKeyPixels(opened, at1), 0);

  // Double-click the rotation row at 1 s: a key there with the channel's value (its rest, 0),
  // selected (white); the clicks scrub the playhead there too. (A double-click lost to a slow
  // frame is two scrubs: tried again.)
  Image added;
  for (int attempt = 0; attempt < 3 && keyPixels(added, at1, selectedKeyWhite) <= 10; ++attempt) {
    session.doubleClick(at1, rotationY);
    away();
    added = screenUntil(
        "timeline-2-added", [&](const Image& image) { return keyPixels(image, at1, selectedKeyWhite) > 10; }, 3000);
  }
  ASSERT_GT(keyPixels(added, at1, selectedKeyWhite), 10) << "a selected key at 1 s (timeline-2-added.png)";
  EXPECT_GT(playheadPixels(added, at1), 8);

  // Drag it to 2 s: it moves (snapped to the 24 fps grid), it is not copied.
  session.drag(at1, rotationY, at2, rotationY, 12, 400);
  away();
  const Image moved = screenUntil(
      "timeline-3-moved", [&](const Image& image) { return keyPixels(image, at2, selectedKeyWhite) > 10; }, 3000);
  EXPECT_GT(keyPixels(moved, at2, selectedKeyWhite), 10) << "the key at 2 s (timeline-3-moved.png)";
  EXPECT_EQ(anyKeyPixels(moved, at1), 0) << "no key left at 1 s";
  EXPECT_GT(playheadPixels(moved, at2), 8) << "the playhead follows the key";
  saveAndWaitFor({2.0}, "after the drag");
  if (const auto keys = rotationKeys(); keys && keys->size() == 1) {
    const double frames = (*keys)[0][0] * kIdleFrameRate;
    EXPECT_NEAR(frames, std::round(frames), 1e-6) << "on the clip's frame grid";
  }

  // Click the ruler (deselects, scrubs to 0.5 s), click the key (selects it, the playhead jumps to
  // it), Delete: gone. Ctrl+Z brings it back in one step; one more undoes the whole drag; redo.
  session.click(atHalf, kRulerTop + kRulerHeight / 2);
  away();
  const Image deselected = screenUntil(
      "timeline-4-deselected", [&](const Image& image) { return keyPixels(image, at2, keyBlue) > 10; }, 3000);
  EXPECT_GT(keyPixels(deselected, at2, keyBlue), 10) << "the key, not selected (blue)";
  EXPECT_GT(playheadPixels(deselected, atHalf), 8);
  session.click(at2, rotationY);
  away();
  const Image reselected = screenUntil(
      "timeline-5-selected", [&](const Image& image) { return keyPixels(image, at2, selectedKeyWhite) > 10; }, 3000);
  EXPECT_GT(keyPixels(reselected, at2, selectedKeyWhite), 10);
  EXPECT_GT(playheadPixels(reselected, at2), 8);
  session.key("Delete");
  const Image deleted = screenUntil(
      "timeline-6-deleted", [&](const Image& image) { return anyKeyPixels(image, at2) == 0; }, 3000);
  EXPECT_EQ(anyKeyPixels(deleted, at2), 0) << "Delete removed the selected key";
  saveAndWaitFor({}, "after Delete");
  session.key("ctrl+z");
  saveAndWaitFor({2.0}, "after Delete and Ctrl+Z");
  session.key("ctrl+z");
  saveAndWaitFor({1.0}, "after a second Ctrl+Z (the drag is one step)");
  session.key("ctrl+shift+z");
  saveAndWaitFor({2.0}, "after redo");
  const Image keyed = session.screenshot("timeline-7-redone");
  EXPECT_GT(keyPixels(keyed, at2, keyBlue), 10) << "the key is back at 2 s";

  // The canvas: show drawing 1 (the shut eye), paint one stroke down the right edge of the left
  // drawing, where the frame's proposed joint toward front_right is empty.
  session.click(kDrawing1X, kDrawing1Y);
  away();
  const Image frame1 = screenUntil(
      "timeline-8-frame1", [&](const Image& image) { return test::differingPixels(keyed, image, kLeftEye) > 5000; },
      3000);
  EXPECT_GT(test::differingPixels(keyed, frame1, kLeftEye), 5000) << "the canvas shows another drawing";
  const long long redBefore = countPixels(frame1, kLeftEyeRightEdge, jointRed);
  const int edgeX = kLeftEye.x1 - 14;  // the middle of the drawing's last column (zoom 14)
  session.drag(edgeX, kLeftEye.y0 + 27, edgeX, kLeftEye.y1 - 21, 12, 300);
  away();
  const Image painted = screenUntil(
      "timeline-9-painted",
      [&](const Image& image) { return countPixels(image, kLeftEyeRightEdge, jointRed) > redBefore + 1500; }, 3000);
  EXPECT_GT(countPixels(painted, kLeftEyeRightEdge, jointRed), redBefore + 1500)
      << "the stroke shows in red over the frame's right edge (timeline-9-painted.png)";
  EXPECT_LT(test::differingPixels(frame1, painted, {652, 243, 862, 411}), 300) << "the right drawing is untouched";

  // Saved: painting over the proposal accepted it and gave it a file of its own beside the frame's
  // drawing; the proposal's content-named file, the other slot and drawing 0's masks are untouched.
  const std::string paintedName = frameDrawing.substr(0, frameDrawing.size() - 4) + ".frame-1.joint-front_right.png";
  session.key("ctrl+s");
  auto savedFrame = [&] {
    const nlohmann::json view = partViewJson(savedJson(project), "eye_l", "front");
    return view.is_object() && view.contains("frames") && view["frames"].size() == 1 ? view["frames"][0]
                                                                                     : nlohmann::json();
  };
  EXPECT_TRUE(waitFor(
      [&] { return savedFrame().is_object() && savedFrame()["jointMasks"].value("front_right", "") == paintedName; },
      10000))
      << savedFrame().dump();
  const nlohmann::json savedFrame1 = savedFrame();
  ASSERT_TRUE(savedFrame1.is_object());
  EXPECT_EQ(savedFrame1.value("drawing", ""), frameDrawing);
  EXPECT_EQ(savedFrame1["jointMasks"].value("front_left", ""), otherProposal);
  EXPECT_EQ(savedFrame1.value("proposedJointMasks", nlohmann::json::array()), nlohmann::json::array({"front_left"}))
      << "painting accepted the proposal toward front_right only";
  EXPECT_EQ(test::readText(home / proposal), proposalBytes) << "the content-named proposal is not rewritten";
  const auto mask = loadPng(home / paintedName);
  ASSERT_TRUE(mask.ok()) << paintedName;
  ASSERT_EQ(mask->width, proposalMask->width);
  ASSERT_EQ(mask->height, proposalMask->height);
  int gained = 0, lost = 0;
  for (int y = 0; y < mask->height; ++y)
    for (int x = 0; x < mask->width; ++x) {
      gained += mask->alpha(x, y) >= 128 && proposalMask->alpha(x, y) < 128;
      lost += mask->alpha(x, y) < 128 && proposalMask->alpha(x, y) >= 128;
    }
  EXPECT_GT(gained, 15) << "the stroke's pixels are in the saved mask";
  EXPECT_EQ(lost, 0) << "a brush only adds";
  EXPECT_EQ(proposalMask->alpha(mask->width - 1, mask->height / 2), 0);
  EXPECT_EQ(mask->alpha(mask->width - 1, mask->height / 2), 255) << "the right edge, where the stroke went";
  EXPECT_EQ(test::readText(home / otherProposal), otherProposalBytes);
  EXPECT_EQ(test::readText(home / "drawings" / "eye_l" / "front.joint-front_right.png"), drawing0Masks[0])
      << "drawing 0's mask is unchanged";
  EXPECT_EQ(test::readText(home / "drawings" / "eye_l" / "front.joint-front_left.png"), drawing0Masks[1]);
  const auto keys = rotationKeys();
  ASSERT_TRUE(keys.has_value());
  EXPECT_EQ(keys->size(), 1u) << "the keys are saved with the mask";

  // Quit: everything is saved, so it closes without asking and leaves no recovery file.
  session.key("ctrl+q");
  EXPECT_EQ(session.waitForExit(5000), 0);
  EXPECT_FALSE(std::filesystem::exists(home / "state" / "standee")) << "no recovery file after a clean exit";
}

}  // namespace
}  // namespace standee
