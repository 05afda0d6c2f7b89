// The editor driven as an artist drives it: real mouse and keyboard events (xdotool) into the
// real program on a virtual X server, screenshots of the screen (ImageMagick's import) read
// back, and the files it saved checked. Coordinates are those of the fixed layout at 1280x720.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <functional>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "screenshot_checks.h"
#include "standee/authoring/zip_archive.h"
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
    for (int i = 0; i < 100 && !std::filesystem::exists("/tmp/.X11-unix/X" + display_.substr(1)); ++i) sleepMs(50);
  }
  ~Session() {
    if (editor_ > 0 && running(editor_)) {
      kill(editor_, SIGKILL);
      waitpid(editor_, nullptr, 0);
    }
    kill(xvfb_, SIGTERM);
    waitpid(xvfb_, nullptr, 0);
  }

  void startEditor(const std::string& args) {
    std::vector<std::string> argv = {kEditor.string(), "--size", "1280x720"};
    std::istringstream words(args);
    for (std::string w; words >> w;) argv.push_back(w);
    editor_ =
        spawn(argv, {"DISPLAY=" + display_, "HOME=" + home_.path().string(),
                     "XDG_CONFIG_HOME=" + (home_ / "config").string(), "XDG_STATE_HOME=" + (home_ / "state").string()});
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
  void drag(int x0, int y0, int x1, int y1, int steps = 12) {
    xdotool("mousemove " + std::to_string(x0) + " " + std::to_string(y0));
    sleepMs(150);
    xdotool("mousedown 1");
    sleepMs(120);
    for (int i = 1; i <= steps; ++i) {
      xdotool("mousemove " + std::to_string(x0 + (x1 - x0) * i / steps) + " " +
              std::to_string(y0 + (y1 - y0) * i / steps));
      sleepMs(60);
    }
    xdotool("mouseup 1");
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
constexpr int kAzimuthBarX0 = 70, kAzimuthBarX1 = 850, kAzimuthBarY = 642;
constexpr Region kPreview{875, 90, 1275, 445};
constexpr int kHeatToggleX = 1205, kHeatToggleY = 79;

TEST(EditorEndToEnd, PaintUndoRedoParameterScrubAndSaveAs) {
  test::TempDir home;
  const auto project = test::sampleCopy(home.path());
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

  // Scrub the azimuth to 100 degrees: the preview shows the character's right side.
  const Image front = session.screenshot("5-front");
  session.click(kAzimuthBarX0 + (kAzimuthBarX1 - kAzimuthBarX0) * 100 / 360, kAzimuthBarY);
  const Image side = session.screenshot("6-side");
  EXPECT_LT(countPixels(side, kPreview, torsoTeal), countPixels(front, kPreview, torsoTeal) * 8 / 10)
      << "seen from the side the torso is narrower";

  // The distortion heat map over the morphs: mostly green (k near 0) on the mannequin.
  const auto heatGreen = [](int r, int g, int b) { return g > 150 && r < 140 && b < 120 && g > r + 40; };
  const long long greenBefore = countPixels(side, kPreview, heatGreen);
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
}

TEST(EditorEndToEnd, AfterACrashTheAutosaveIsOfferedAndRestored) {
  test::TempDir home;
  const auto project = test::sampleCopy(home.path());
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

long long differingPixels(const Image& a, const Image& b) {
  if (a.width != b.width || a.height != b.height) return -1;
  long long n = 0;
  for (std::size_t i = 0; i + 3 < a.rgba.size(); i += 4)
    n += std::abs(a.rgba[i] - b.rgba[i]) + std::abs(a.rgba[i + 1] - b.rgba[i + 1]) +
             std::abs(a.rgba[i + 2] - b.rgba[i + 2]) >
         30;
  return n;
}

double headFrontY(const std::filesystem::path& project) {
  auto loaded = loadProject(project);
  if (!loaded.ok()) return -1;
  const Part* head = loaded->project.findPart("head");
  return head ? head->view(View::Front).placement.y : -1;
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
  EXPECT_GT(differingPixels(preview, opened), 10000);
  EXPECT_GT(countPixels(opened, kPreview, torsoTeal), 200);
}

}  // namespace
}  // namespace standee
