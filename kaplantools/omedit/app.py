"""One OMEdit process under its own Xvfb display, with a settings file and temporary directory of its own.

Every wait is bounded: windows are waited for by name (``xdotool search --sync``), compiler work by
the communication log (kaplantools.omedit.log) falling quiet or showing the expected call.
Screen positions are those of OMEdit's default layout in a 1600x1000 main window at (0, 0).
"""
from __future__ import annotations

import os
import shutil
import subprocess
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable, Sequence

import numpy as np

from ..paths import REPO_ROOT
from .log import Call, CommunicationLog
from .sheet import Sheet, find_sheet
from .tree import row_of, rows_of_all

#: The launcher printed by ../shared/tools/omedit/setup.sh; overrides the default location.
OMEDIT_ENV = "KAPLANHYDRO_OMEDIT"
DEFAULT_LAUNCHER = Path.home() / ".cache" / "kaplanhydro" / "omedit" / "omedit-rust" / "run_omedit.sh"
SETUP_SCRIPT = REPO_ROOT.parent / "shared" / "tools" / "omedit" / "setup.sh"
HELPERS = ("Xvfb", "xdotool", "import", "convert")
SCREEN = (1600, 1000)
#: How often a wait looks at the log (a stat and its last 8 kB; the calls since a mark are read from there).
POLL = 0.05
#: How long the log must stay still, with no call under way, for OMEdit's compiler to count as idle: a step's
#: calls come less than 0.2 s apart on an idle machine. Check Model's messages are fetched in calls after it,
#: so its wait is longer (CHECK_QUIET).
QUIET, CHECK_QUIET = 0.3, 0.6
#: The Libraries browser filters a while after the last key, without a compiler call to wait for; an
#: "expand all" before that expands the whole library, and the rows then differ from the computed ones.
FILTER_DELAY = 1.0

#: The Libraries browser's filter box, its "expand all" button, its first row (24 px per row), and the
#: number of the lowest row it shows whole without scrolling (the Elements browser starts below it).
FILTER_BOX = (92, 92)
EXPAND_ALL = (197, 93)
FIRST_ROW_Y, ROW_HEIGHT = 125, 24
LAST_ROW = 15
#: The model window's view buttons and the Check Model button of the tool bar.
ICON_VIEW, DIAGRAM_VIEW = (276, 107), (300, 107)
CHECK_MODEL = (821, 41)
#: The drawing area of a model window.
CANVAS = (264, 122, 1330, 585)  # x, y, width, height
CANVAS_FULL = (264, 122, 1330, 750)  # with the Messages browser folded away
#: Simulation -> Simulate (the menu item has no short cut), and the Modeling perspective's tab.
SIMULATION_MENU, SIMULATE_ITEM = (205, 11), (224, 135)
MODELING_TAB = (1319, 980)
#: The Plotting perspective: the Variables browser's filter, "expand all", the check box of the
#: third row (a variable "a.b" under the result file's row and its component's row), the plot.
VARIABLES_FILTER, VARIABLES_EXPAND_ALL = (1359, 92), (1539, 92)
THIRD_VARIABLE_CHECKBOX = (1264, 309)
PLOT = (264, 120, 922, 516)

#: Settings of a first start without the network: no Modelica Standard Library loaded at start
#: (it is not installed here; OMEdit would try to download its package index), no news feed, and
#: gcc for the simulation code (OMEdit's default, clang, is not among the compilers setup.sh provides).
SETTINGS = """[General]
loadLatestModelica=false
forceModelicaLoad=false
loadOpenModelicaOnStartup=false

[welcomePage]
showLatestNews=false

[simulation]
compiler=gcc
cxxCompiler=g++

[notifications]
alwaysAskForDraggedComponentName=false
"""


class OMEditError(RuntimeError):
    """OMEdit did not do what a step expected within its time bound."""


def find_omedit() -> Path:
    """run_omedit.sh: ``$KAPLANHYDRO_OMEDIT`` or setup.sh's default location; the X helpers on PATH."""
    explicit = os.environ.get(OMEDIT_ENV)
    launcher = Path(explicit) if explicit else DEFAULT_LAUNCHER
    if not (launcher.is_file() and os.access(launcher, os.X_OK)):
        raise FileNotFoundError(f"no OMEdit launcher at {launcher} (run {SETUP_SCRIPT}, which prints it, "
                                f"and set ${OMEDIT_ENV})")
    missing = [h for h in HELPERS if shutil.which(h) is None]
    if missing:
        raise FileNotFoundError(f"OMEdit is there but not {', '.join(missing)} (setup.sh installs them)")
    return launcher


def _pointer(xy: tuple[int, int]) -> list[str]:
    # Not "mousemove --sync": it waits for a motion event, which never comes when the pointer is there.
    return ["mousemove", str(xy[0]), str(xy[1])]


def _path(start: tuple[int, int], end: tuple[int, int], steps: int, pause: float) -> list[str]:
    """xdotool commands moving the pointer from ``start`` to ``end`` in ``steps`` moves ``pause`` s apart."""
    out: list[str] = []
    for i in range(1, steps + 1):
        out += _pointer((start[0] + (end[0] - start[0]) * i // steps, start[1] + (end[1] - start[1]) * i // steps))
        out += ["sleep", f"{pause:g}"]
    return out


@dataclass
class OMEdit:
    """A running OMEdit. ``start()`` returns once its main window is up and the compiler is idle."""

    launcher: Path
    workdir: Path
    files: tuple[Path, ...] = ()
    display: str = ""
    log: CommunicationLog = field(init=False)
    _xvfb: subprocess.Popen | None = field(default=None, init=False)
    _proc: subprocess.Popen | None = field(default=None, init=False)
    window: str = field(default="", init=False)

    def env(self) -> dict[str, str]:
        return {**os.environ, "DISPLAY": self.display, "XDG_CONFIG_HOME": str(self.workdir / "config"),
                "TMPDIR": str(self.workdir / "tmp"), "XDG_RUNTIME_DIR": str(self.workdir / "tmp")}

    def start(self, timeout: float = 420.0) -> "OMEdit":
        settings = self.workdir / "config" / "openmodelica" / "omedit.ini"
        settings.parent.mkdir(parents=True, exist_ok=True)
        settings.write_text(SETTINGS, encoding="utf-8")
        (self.workdir / "tmp").mkdir(parents=True, exist_ok=True)
        self.log = CommunicationLog(self.workdir / "tmp")
        read, write = os.pipe()
        self._xvfb = subprocess.Popen(["Xvfb", "-displayfd", str(write), "-screen", "0",
                                       f"{SCREEN[0]}x{SCREEN[1]}x24", "-nolisten", "tcp"],
                                      pass_fds=(write,), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        os.close(write)
        with os.fdopen(read) as pipe:
            number = pipe.readline().strip()
        if not number:
            raise OMEditError("Xvfb did not report a display")
        self.display = f":{number}"
        output = open(self.workdir / "omedit.out", "w", encoding="utf-8")
        self._proc = subprocess.Popen([str(self.launcher), *map(str, self.files)], env=self.env(),
                                      cwd=self.workdir, stdout=output, stderr=subprocess.STDOUT)
        t0 = time.monotonic()
        self.window = self.wait_window("^OMEdit - ", timeout)
        self.xdo("windowmove", self.window, "0", "0")
        self.xdo("windowsize", self.window, str(SCREEN[0]), str(SCREEN[1]))
        self.wait_idle(timeout - (time.monotonic() - t0))
        return self

    def close(self) -> None:
        # Xvfb is ended even when OMEdit is slow to die (at a load of 50 it outlived a 10 s wait after SIGKILL).
        for proc in (self._proc, self._xvfb):
            if proc is not None and proc.poll() is None:
                proc.terminate()
                try:
                    proc.wait(timeout=10)
                except subprocess.TimeoutExpired:
                    proc.kill()
                    try:
                        proc.wait(timeout=60)
                    except subprocess.TimeoutExpired:
                        pass

    # -- low-level driving ------------------------------------------------------------------------
    def xdo(self, *args: str, timeout: float = 30.0) -> str:
        proc = subprocess.run(["xdotool", *args], env=self.env(), capture_output=True, text=True,
                              timeout=timeout)
        if proc.returncode != 0:
            raise OMEditError(f"xdotool {' '.join(args)} failed: {proc.stderr.strip()}")
        return proc.stdout.strip()

    def wait_window(self, name: str, timeout: float) -> str:
        """The id of the first window whose name matches the regular expression ``name``."""
        try:
            out = self.xdo("search", "--sync", "--onlyvisible", "--name", name, timeout=timeout)
        except subprocess.TimeoutExpired:
            raise OMEditError(f"no window named {name!r} within {timeout:.0f} s") from None
        return out.split()[0]

    def click(self, xy: tuple[int, int], button: int = 1, repeat: int = 1) -> None:
        self.xdo(*_pointer(xy), "sleep", "0.1", "click", "--repeat", str(repeat), "--delay", "80", str(button))

    def key(self, *keys: str) -> None:
        self.xdo("key", "--delay", "40", *keys)

    def type_text(self, text: str) -> None:
        self.xdo("type", "--delay", "15", text)

    def drag(self, start: tuple[int, int], end: tuple[int, int], steps: int = 12) -> None:
        """Press at ``start``, move in steps, release at ``end``: a drag inside a diagram (a connection)."""
        self.xdo(*_pointer(start), "sleep", "0.1", "mousedown", "1", *_path(start, end, steps, 0.04),
                 "sleep", "0.2", "mouseup", "1")

    def drag_item(self, start: tuple[int, int], end: tuple[int, int], steps: int = 8) -> None:
        """Drag a row of an item view (the Libraries browser) to ``end``, with the timing a Qt drag needs.

        Qt's item view starts a drag only on a second mouse move after the press, once the pointer is
        more than QApplication::startDragDistance (10 px) from the press; the drop is accepted only if
        the target has answered a move over it before the release. Moves sent at once can be merged into
        one event, and a release right after the last move can come before the target's answer; so:
        small steps past the drag distance with short waits, a wait for the drag to start, the way to the
        target in steps, a wait, a one-pixel move there and back (a move the target answers), a wait, the
        release. One xdotool call, so that the machine's load does not stretch the pauses between steps.
        """
        beyond = (start[0] + 30, start[1])
        self.xdo(*_pointer(start), "sleep", "0.1", "mousedown", "1", "sleep", "0.2",
                 *_path(start, beyond, 6, 0.03), "sleep", "0.25", *_path(beyond, end, steps, 0.03),
                 "sleep", "0.25", *_pointer((end[0] + 1, end[1])), "sleep", "0.05", *_pointer(end),
                 "sleep", "0.25", "mouseup", "1")

    def _diagnosis(self, name: str) -> None:
        """A screenshot kept in OMEdit's folder for the diagnosis of a step that is then repeated."""
        try:
            self.screenshot(self.workdir / name)
        except (subprocess.SubprocessError, OSError):
            pass  # the repeat matters, not the picture

    def screenshot(self, path: Path, crop: tuple[int, int, int, int] | None = None) -> Path:
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_name(path.name + ".tmp.png")
        geometry = ["-crop", "{2}x{3}+{0}+{1}".format(*crop)] if crop else []
        subprocess.run(["import", "-window", "root", *geometry, "+repage", str(tmp)], env=self.env(),
                       check=True, timeout=120, capture_output=True)
        tmp.replace(path)
        return path

    def screenshot_until(self, path: Path, crop: tuple[int, int, int, int], accept: Callable[[np.ndarray], bool],
                         what: str, timeout: float = 20.0) -> Path:
        """Screenshots of ``crop`` until ``accept`` holds for one (its RGB pixels, 0..1); that one is kept at
        ``path``. For what the screen shows without a compiler call: a view switched, a curve drawn."""
        from matplotlib.image import imread

        end = time.monotonic() + timeout
        while True:
            shot = self.screenshot(path, crop)
            if accept(np.atleast_3d(imread(shot))[..., :3]):  # an all-grey screen is saved as a grey PNG
                return shot
            if time.monotonic() >= end:
                raise OMEditError(f"the screen did not show {what} within {timeout:.0f} s (see {shot})")
            time.sleep(0.2)

    # -- waiting on the compiler -------------------------------------------------------------------
    def wait_idle(self, timeout: float = 60.0, quiet: float = QUIET) -> None:
        """Until the log has not grown for ``quiet`` seconds with no compiler call under way."""
        end = time.monotonic() + timeout
        size, since = -1, time.monotonic()
        while time.monotonic() < end:
            now = self.log.path.stat().st_size if self.log.path.is_file() else 0
            if now != size or self.log.in_call():
                size, since = now, time.monotonic()
            elif time.monotonic() - since >= quiet:
                return
            if self._proc is not None and self._proc.poll() is not None:
                raise OMEditError(f"OMEdit exited with {self._proc.returncode} (see {self.workdir}/omedit.out)")
            time.sleep(POLL)
        raise OMEditError(f"OMEdit's compiler still busy after {timeout:.0f} s")

    def wait_call(self, mark: int, done: Callable[[Call], bool], timeout: float, what: str,
                  quiet: float = QUIET) -> list[Call]:
        """The calls since ``mark`` once one of them satisfies ``done``, then the log falls quiet."""
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            calls = self.log.since(mark)
            if any(done(c) for c in calls):
                self.wait_idle(max(1.0, end - time.monotonic()), quiet)
                return self.log.since(mark)
            if self._proc is not None and self._proc.poll() is not None:
                raise OMEditError(f"OMEdit exited while waiting for {what}")
            time.sleep(POLL)
        raise OMEditError(f"OMEdit did not {what} within {timeout:.0f} s")

    # -- user actions --------------------------------------------------------------------------
    def show_in_tree(self, name: str, timeout: float = 90.0) -> tuple[int, int]:
        """Filter the Libraries browser down to ``name``, expand it; the screen position of its row."""
        pattern, row = row_of(name)
        self.click(FILTER_BOX)
        self.key("ctrl+a")
        self.type_text(pattern)
        time.sleep(FILTER_DELAY)
        self.wait_idle(timeout)
        for _ in range(name.count(".")):  # each click expands the level OMEdit has just loaded
            self.click(EXPAND_ALL)
            self.wait_idle(timeout)
        return 150, FIRST_ROW_Y + ROW_HEIGHT * row

    def show_all_in_tree(self, names: Sequence[str], timeout: float = 90.0) -> dict[str, tuple[int, int]]:
        """Filter the Libraries browser down to all of ``names`` at once and expand it; the screen position of
        each row. The rows stay put while classes are opened from them, so each then takes one double-click
        (``open_class(name, at=...)``) instead of a filter and an expansion of its own."""
        pattern, rows = rows_of_all(names)
        low = [n for n, row in rows.items() if row > LAST_ROW]
        if low:
            raise ValueError(f"show_all_in_tree: {low} would be below the Libraries browser's visible rows "
                             "(kaplantools.omedit.tree.groups_that_fit cuts a list into groups that fit)")
        self.click(FILTER_BOX)
        self.key("ctrl+a")
        self.type_text(pattern)
        time.sleep(FILTER_DELAY)
        self.wait_idle(timeout)
        for _ in range(max(n.count(".") for n in names)):  # each click expands the level OMEdit has just loaded
            self.click(EXPAND_ALL)
            self.wait_idle(timeout)
        return {n: (150, FIRST_ROW_Y + ROW_HEIGHT * row) for n, row in rows.items()}

    def open_class(self, name: str, timeout: float = 90.0, at: tuple[int, int] | None = None) -> list[Call]:
        """Double-click ``name`` in the Libraries browser (at its row ``at`` from :meth:`show_all_in_tree`, else
        found by filtering): it opens in its default view. A wrong row opens another class, and the wait for
        ``name``'s ``getModelInstance`` then fails."""
        xy = at if at is not None else self.show_in_tree(name, timeout)
        mark = self.log.mark()
        self.click(xy, repeat=2)
        return self.wait_call(mark, lambda c: c.command.startswith(f'getModelInstance("{name}"'), timeout,
                              f"open {name}")

    def sheet(self) -> Sheet:
        """Where the open diagram's white sheet (its coordinate extent, -100..100) is on the screen."""
        from matplotlib.image import imread

        shot = self.screenshot(self.workdir / "sheet.png", CANVAS_FULL)
        pixels = np.atleast_3d(imread(shot))[..., :3]  # ImageMagick writes an all-grey screen as grey PNG
        try:
            return find_sheet(np.all(pixels > 0.999, axis=2), offset=CANVAS_FULL[:2])
        except ValueError as error:
            raise OMEditError(f"no diagram sheet on the screen ({error}; see {shot})") from None

    def new_model(self, name: str, timeout: float = 60.0) -> None:
        """File -> New Modelica Class (Ctrl+N, from the Modeling perspective: the welcome page's button moves
        with the Messages browser), its name, OK; returns once OMEdit has opened the new model."""
        self.click(MODELING_TAB)
        mark = self.log.mark()
        self.key("ctrl+n")
        self.wait_window("^OMEdit - Creates a new Modelica Class$", timeout)
        self.type_text(name)
        self.key("Return")
        self.wait_call(mark, lambda c: c.command.startswith(f'getModelInstance("{name}"'), timeout, f"create {name}")

    def _evidence(self, mark: int, done: Callable[[Call], bool], end: float, settle: float) -> Call | None:
        """The first call since ``mark`` that satisfies ``done`` (once the log is quiet again), or None when
        the log has not grown for ``settle`` s: the gesture did nothing, and OMEdit waits for the next one."""
        size, since = -1, time.monotonic()
        while time.monotonic() < end:
            found = [c for c in self.log.since(mark) if done(c)]
            if found:
                self.wait_idle(max(1.0, end - time.monotonic()))
                return found[0]
            now = self.log.path.stat().st_size if self.log.path.is_file() else 0
            if now != size or self.log.in_call():
                size, since = now, time.monotonic()
            elif time.monotonic() - since >= settle:
                return None
            if self._proc is not None and self._proc.poll() is not None:
                raise OMEditError(f"OMEdit exited (see {self.workdir}/omedit.out)")
            time.sleep(POLL)
        return None

    def place(self, model: str, class_name: str, at: tuple[int, int], row: tuple[int, int] | None = None,
              timeout: float = 90.0, attempts: int = 3, settle: float = 8.0) -> Call:
        """Drag ``class_name`` from the Libraries browser (its ``row`` from :meth:`show_all_in_tree`, else
        found by filtering) onto the screen point ``at`` of ``model``'s diagram; OMEdit's addComponent call.

        A drop shows in the communication log at once (OMEdit asks the compiler about the class, then adds
        it). When the log stays still for ``settle`` s after the release, the drag did not start or the drop
        was refused: Escape ends whatever is left of it and the drag is repeated, up to ``attempts`` times.
        """
        row = row if row is not None else self.show_in_tree(class_name, timeout)
        end = time.monotonic() + timeout

        def added(c: Call) -> bool:
            return c.command.startswith("addComponent(") and f",{class_name},{model}," in c.command

        def other(c: Call) -> bool:
            return c.command.startswith("addComponent(") and f",{model}," in c.command and not added(c)

        for attempt in range(1, attempts + 1):
            # While the compiler works the GUI thread takes no events; moves queued meanwhile would come as
            # one burst, which starts no drag.
            self.wait_idle(max(1.0, end - time.monotonic()), quiet=0.1)
            mark = self.log.mark()
            self.drag_item(row, at)
            call = self._evidence(mark, lambda c: added(c) or other(c), end, settle)
            if call is not None and other(call):
                self._diagnosis(f"wrong_drop_{class_name}.png")
                raise OMEditError(f"the row at {row} dropped another class than {class_name}: {call.command}")
            if call is not None:
                return call
            self._diagnosis(f"failed_drop_{class_name}_{attempt}.png")
            self.key("Escape")
        raise OMEditError(f"{attempts} drags of {class_name} onto {model} at {at} added no component "
                          f"(screenshots in {self.workdir})")

    def switch_to(self, name: str, timeout: float = 90.0) -> None:
        """Bring the already open ``name`` to the front (a double-click in the tree, no compiler call)."""
        self.click(MODELING_TAB)
        time.sleep(0.5)
        self.click(self.show_in_tree(name, timeout), repeat=2)
        self.wait_idle(timeout)
        time.sleep(0.5)

    def simulate(self, name: str, timeout: float = 600.0) -> Path:
        """Simulation -> Simulate on the open model; its result file once OMEdit has read it."""
        self.click(MODELING_TAB)
        time.sleep(0.5)
        self.click(SIMULATION_MENU)
        time.sleep(0.7)  # the menu opens without a window name or compiler call to wait for
        self.click(SIMULATE_ITEM)
        end = time.monotonic() + timeout
        short = name.rsplit(".", 1)[-1]
        while time.monotonic() < end:
            found = sorted(self.log.root.glob(f"OpenModelica_*/OMEdit/{name}/{short}_res.mat"))
            if found:
                self.wait_idle(max(1.0, end - time.monotonic()))
                time.sleep(1.0)  # OMEdit reads the file into the Variables browser after the run ends
                return found[0]
            if self._proc is not None and self._proc.poll() is not None:
                raise OMEditError(f"OMEdit exited while simulating {name}")
            time.sleep(0.25)
        raise OMEditError(f"OMEdit did not simulate {name} within {timeout:.0f} s")

    def plot(self, variable: str) -> None:
        """Tick ``variable`` (a component's variable, "dam.level") in the Variables browser (the curve is
        drawn a moment later: :meth:`screenshot_until`)."""
        if variable.count(".") != 1:
            raise ValueError(f"plot: {variable!r} is not of the form component.variable")
        self.click(VARIABLES_FILTER)
        self.key("ctrl+a")
        self.type_text(variable)
        time.sleep(1.0)  # the browser filters after a pause in the typing
        self.click(VARIABLES_EXPAND_ALL)
        time.sleep(1.0)
        self.click(THIRD_VARIABLE_CHECKBOX)

    def check_model(self, name: str, timeout: float = 120.0) -> Call:
        mark = self.log.mark()
        self.click(CHECK_MODEL)
        calls = self.wait_call(mark, lambda c: c.command == f'checkModel("{name}")', timeout, f"check {name}",
                               CHECK_QUIET)
        return next(c for c in calls if c.command == f'checkModel("{name}")')

    # -- building a model by hand --------------------------------------------------------------
    def connect(self, start: tuple[int, int], end: tuple[int, int], model: str, timeout: float = 60.0,
                attempts: int = 3, settle: float = 8.0) -> Call:
        """Draw a connection from the connector at ``start`` to the one at ``end``, as a user does.

        OMEdit starts a connection when the mouse moves with the button held on a connector, and ends
        it on the next press over a connector (GraphicsView's mouse press, not the release): a drag to
        the end connector followed by a click there. Without an addConnection (the log still for
        ``settle`` s), Escape drops the half-drawn line and the gesture is repeated.
        """
        deadline = time.monotonic() + timeout

        def added(c: Call) -> bool:
            return c.command.startswith("addConnection(") and f",{model}," in c.command

        for attempt in range(1, attempts + 1):
            self.wait_idle(max(1.0, deadline - time.monotonic()), quiet=0.1)
            mark = self.log.mark()
            self.drag(start, end, steps=12)
            self.xdo("sleep", "0.2", "click", "1")
            call = self._evidence(mark, added, deadline, settle)
            if call is not None:
                return call
            self._diagnosis(f"failed_connection_{start[0]}_{start[1]}_{attempt}.png")
            self.key("Escape")
        raise OMEditError(f"{attempts} drags from {start} to {end} in {model} added no connection "
                          f"(screenshots in {self.workdir})")

    def set_parameter(self, component: tuple[int, int], name: str, model: str, field: tuple[int, int],
                      value: str, timeout: float = 90.0) -> Call:
        """Double-click the component ``name`` at ``component``, type ``value`` into its parameter dialog's
        field at ``field`` (relative to the dialog's top-left corner) and confirm with Return (OK)."""
        mark = self.log.mark()
        end = time.monotonic() + timeout
        for attempt in range(3):
            # Under a heavy load the two clicks can arrive too far apart to make a double-click.
            self.click(component, repeat=2)
            try:
                dialog = self.wait_window(f"Element Parameters - {name} in {model}$",
                                          min(30.0, max(1.0, end - time.monotonic())))
                break
            except OMEditError:
                if attempt == 2 or time.monotonic() >= end:
                    raise
        geometry = self.xdo("getwindowgeometry", dialog)
        x0, y0 = (int(v) for v in geometry.split("Position:")[1].split("(")[0].strip().split(","))
        self.click((x0 + field[0], y0 + field[1]))
        self.key("ctrl+a")
        self.type_text(value)
        self.key("Return")

        def modified(c: Call) -> bool:
            return "ModifierValue(" in c.command and name in c.command

        call = next(c for c in self.wait_call(mark, modified, timeout, f"set a parameter of {name}") if modified(c))
        while time.monotonic() < end:  # the dialog closes after the compiler has taken the value
            try:
                self.xdo("search", "--onlyvisible", "--name", f"Element Parameters - {name} in {model}$")
            except OMEditError:
                return call
            time.sleep(0.1)
        raise OMEditError(f"the parameter dialog of {name} did not close within {timeout:.0f} s")

    def save_as(self, path: Path, model: str, timeout: float = 90.0) -> Path:
        """Ctrl+S on the new, never saved ``model``: OMEdit asks for a file; the file once it is written."""
        path = Path(path)
        self.key("ctrl+s")
        self.wait_window(f"Save model {model} as", timeout)
        time.sleep(0.5)
        self.key("ctrl+a")
        self.type_text(str(path))
        self.key("Return")
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            if path.is_file() and f"end {model};" in path.read_text(encoding="utf-8", errors="replace"):
                self.wait_idle(max(1.0, end - time.monotonic()))
                return path
            time.sleep(0.1)
        raise OMEditError(f"OMEdit did not save {model} to {path} within {timeout:.0f} s")
