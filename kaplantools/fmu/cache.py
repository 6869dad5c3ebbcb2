"""A persistent cache of the FMUs the project route builds, shared by every program and test run of a user.

An entry is keyed by the SHA-256 of everything the built FMU depends on:

- the flattened model: rumoca's DAE export as the route reads it (:class:`~.dae.FlatDae`), which holds
  every variable, equation, function and attribute of the model and the name and full text of every
  Modelica file rumoca read (its ``source_map``: the whole library, and for ``--file`` models the file
  itself and the other roots' files it used);
- the FMU's identifier and DefaultExperiment (the relative tolerance the wrapper defaults to);
- the compiler's own code: every file of ``kaplantools/fmu`` (Python, the C wrapper and the Rosenbrock
  template) and every other module of ``kaplantools`` that these import, by content;
- the tools: the rumoca, CasADi, fmpy and NumPy releases, the Python version and machine, the C compiler
  (its resolved path and ``--version`` banner) and the environment variables GCC reads.

The compiler flags are part of :mod:`.build`'s code, so they are in the key too.  Nothing else enters
the build, so an entry is never stale: a changed input is another key.  Failed builds are not stored.

The folder is ``$KAPLANHYDRO_FMU_CACHE`` when set (``off``, ``0``, ``no`` or ``false`` switch the cache
off), else ``$XDG_CACHE_HOME/kaplanhydro/fmus`` or ``~/.cache/kaplanhydro/fmus``.  Deleting it is safe.
The warnings a build gave (an under-determined start, say) are stored with its entry and given again
on every hit.  An entry is written to a temporary file and renamed into place, so a reader never sees half an FMU; a
build holds an exclusive lock (``flock``) on its key, so that a second process that wants the same
FMU waits and then reads it instead of building it again.  ``$KAPLANHYDRO_FMU_BUILD_LOG`` names a file
to which every build appends one line: whether it came from the cache, the identifier, the model and
the seconds it took.  Entries that nobody has used for 30 days are deleted when a new one is stored.
"""
from __future__ import annotations

import dataclasses
import hashlib
import importlib
import json
import os
import platform
import re
import shutil
import subprocess
import sys
import time
import uuid
import warnings
import zipfile
from contextlib import contextmanager
from importlib import metadata
from pathlib import Path
from typing import Any, Callable, Iterator, Mapping, Sequence

CACHE_ENV = "KAPLANHYDRO_FMU_CACHE"
LOG_ENV = "KAPLANHYDRO_FMU_BUILD_LOG"
OFF_VALUES = ("off", "0", "no", "false")
#: Entries unused for this long are deleted when a new one is stored (an edited compiler or library
#: leaves the old ones behind; 14 example FMUs take about 4 MB).
MAX_AGE_DAYS = 30.0
#: Raised whenever the layout of an entry or the make-up of the key changes.
FORMAT = 1
#: Releases that decide what the route generates (rumoca flattens, CasADi generates the C code, NumPy
#: solves the start values) or that the FMU is validated against (fmpy).
TOOL_DISTRIBUTIONS = ("rumoca", "casadi", "fmpy", "numpy")
#: GCC's environment: include and library search paths and the location of its own programs.
COMPILER_ENVIRONMENT = ("CPATH", "C_INCLUDE_PATH", "LIBRARY_PATH", "COMPILER_PATH", "GCC_EXEC_PREFIX")
PACKAGE_DIR = Path(__file__).resolve().parent


def _source_stats(top: Path) -> dict[Path, tuple[int, int]]:
    """Modification time and size of every Python file of the ``top`` package (kaplantools)."""
    stats = {}
    for path in top.rglob("*.py"):
        if "__pycache__" not in path.parts:
            stat = path.stat()
            stats[path.resolve()] = (stat.st_mtime_ns, stat.st_size)
    return stats


#: The kaplantools sources as this process found them when it imported the FMU route.  The key hashes the
#: files on disk; a long-lived process whose imported code is older than those files would otherwise store
#: an FMU its old code built under the key of the new code (see :func:`code_changed_since_import`).
_SOURCES_AT_IMPORT = _source_stats(PACKAGE_DIR.parent)


class UnhashableModelError(TypeError):
    """The flattened model holds a value the key cannot describe exactly (the build then bypasses the cache)."""


@dataclasses.dataclass(frozen=True)
class FmuCache:
    """The cache folder; entries are ``<key>.fmu``, their locks ``<key>.lock``."""

    directory: Path

    def entry(self, key: str) -> Path:
        return self.directory / f"{key}.fmu"

    def fetch(self, key: str, dest: Path) -> bool:
        """Copy the entry of ``key`` to ``dest`` (atomically); False when there is no intact entry."""
        entry = self.entry(key)
        if not entry.is_file():
            return False
        if not _intact(entry):
            # Not written by this module (renames are atomic): a damaged disk or a hand edit. Rebuild.
            entry.unlink(missing_ok=True)
            return False
        try:
            notes = json.loads(self.notes(key).read_text(encoding="utf-8"))
            _copy_atomically(entry, dest)
            for used in (entry, self.notes(key)):  # the age that prune() reads is the time of the last use
                os.utime(used)
        except (FileNotFoundError, ValueError):  # pruned by another process just now, or not this format
            return False
        # The build's warnings (e.g. an under-determined start) are the user's to see on every build.
        for note in notes:
            warnings.warn(note["message"], _warning_category(note["category"]), stacklevel=4)
        return True

    def notes(self, key: str) -> Path:
        """The warnings the build of ``key`` gave (JSON), written before the entry itself."""
        return self.directory / f"{key}.warnings.json"

    def store(self, key: str, fmu: Path, caught: Sequence[warnings.WarningMessage] = ()) -> None:
        """Make ``fmu`` the entry of ``key`` and ``caught`` its warnings (temporary files, then renames:
        the last complete copy wins), and remove the entries nobody has used for :data:`MAX_AGE_DAYS`."""
        notes = [{"category": f"{w.category.__module__}.{w.category.__qualname__}", "message": str(w.message)}
                 for w in caught]
        self.directory.mkdir(parents=True, exist_ok=True)
        tmp = self.directory / f".{key}.{uuid.uuid4().hex}.part"
        try:
            tmp.write_text(json.dumps(notes), encoding="utf-8")
            tmp.replace(self.notes(key))
        finally:
            tmp.unlink(missing_ok=True)
        _copy_atomically(fmu, self.entry(key))
        self.prune()

    def prune(self, max_age_days: float = MAX_AGE_DAYS) -> list[Path]:
        """Delete the entries (and their locks) last used more than ``max_age_days`` ago; returns them."""
        limit = time.time() - max_age_days * 86400.0
        removed = []
        for path in [*self.directory.glob("*.fmu"), *self.directory.glob("*.warnings.json"),
                     *self.directory.glob("*.lock")]:
            try:
                if path.stat().st_mtime < limit:
                    path.unlink()
                    removed.append(path)
            except FileNotFoundError:
                continue
        return removed

    @contextmanager
    def lock(self, key: str) -> Iterator[bool]:
        """Hold the key's exclusive lock (another process asking for it waits until it is released);
        yields False, with a warning, when the folder cannot be written (the build then goes on uncached)."""
        try:
            self.directory.mkdir(parents=True, exist_ok=True)
            handle = open(self.directory / f"{key}.lock", "a")
        except OSError as error:
            warnings.warn(f"FMU cache {self.directory} is not usable ({error}); building without it", stacklevel=4)
            yield False
            return
        with handle:
            try:
                import fcntl
            except ImportError:  # no flock (Windows): renames alone keep the entries whole
                yield True
                return
            fcntl.flock(handle, fcntl.LOCK_EX)
            # prune() reads a lock's age from its mtime: a lock in use must not look a month old, or it
            # would be deleted under a waiting process and a third one would lock a new file beside it.
            os.utime(handle.fileno())
            try:
                yield True
            finally:
                fcntl.flock(handle, fcntl.LOCK_UN)

    def get_or_build(self, key: str, dest: Path, build: Callable[[], Path], label: str = "") -> Path:
        """``dest`` from the entry of ``key``, else from ``build()`` (which writes ``dest``), then stored."""
        t0 = time.perf_counter()
        if self.fetch(key, dest):
            log_build("cache", label, time.perf_counter() - t0)
            return dest
        with self.lock(key) as usable:
            if usable and self.fetch(key, dest):  # built by another process while this one waited
                log_build("cache", label, time.perf_counter() - t0)
                return dest
            with warnings.catch_warnings(record=True) as caught:
                warnings.simplefilter("always")
                built = build()
            if usable:
                try:
                    self.store(key, built, caught)
                except OSError as error:
                    warnings.warn(f"FMU cache {self.directory}: cannot store {label}: {error}", stacklevel=3)
            for w in caught:  # as the build gave them
                warnings.warn_explicit(w.message, w.category, w.filename, w.lineno)
        log_build("built" if usable else "uncached", label, time.perf_counter() - t0)
        return built


def default_cache(environ: Mapping[str, str] | None = None) -> FmuCache | None:
    """The user's cache folder from the environment (see the module's docstring); None when switched off."""
    environ = os.environ if environ is None else environ
    explicit = environ.get(CACHE_ENV, "").strip()
    if explicit.lower() in OFF_VALUES:
        return None
    if explicit:
        return FmuCache(Path(explicit).expanduser())
    base = environ.get("XDG_CACHE_HOME", "").strip()
    root = Path(base).expanduser() if base else Path.home() / ".cache"
    return FmuCache(root / "kaplanhydro" / "fmus")


def build_key(dae: Any, identifier: str, experiment: Mapping[str, float] | None, compiler: str,
              code_dir: Path = PACKAGE_DIR) -> str:
    """The cache key of building ``dae`` as ``identifier`` with ``compiler`` (see the module's docstring)."""
    parts = key_parts(dae, identifier, experiment, compiler, code_dir)
    return hashlib.sha256(json.dumps(parts, sort_keys=True).encode()).hexdigest()


def key_parts(dae: Any, identifier: str, experiment: Mapping[str, float] | None, compiler: str,
              code_dir: Path = PACKAGE_DIR) -> dict[str, Any]:
    """What :func:`build_key` hashes, one digest or version per ingredient."""
    return {
        "format": FORMAT,
        "model": model_fingerprint(dae),
        "identifier": identifier,
        "experiment": {str(k): repr(float(v)) for k, v in sorted((experiment or {}).items())},
        "code": code_fingerprint(code_dir),
        "tools": tool_versions(),
        "compiler": compiler_identity(compiler),
    }


def model_fingerprint(dae: Any) -> str:
    """SHA-256 of the flattened model, written out exactly (JSON: floats by ``repr``, keys and sets sorted)."""
    try:
        text = json.dumps(dae, default=_plain, sort_keys=True, allow_nan=True, separators=(",", ":"))
    except (TypeError, ValueError) as error:  # e.g. mixed key types, which cannot be sorted
        raise UnhashableModelError(f"cannot write the flattened model into an FMU cache key: {error}") from error
    return hashlib.sha256(text.encode()).hexdigest()


def _plain(value: Any) -> Any:
    """JSON of what :func:`json.dumps` does not know: dataclasses (with their class), sets, NumPy values."""
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        return {"__class__": f"{type(value).__module__}.{type(value).__qualname__}",
                **{f.name: getattr(value, f.name) for f in dataclasses.fields(value)}}
    if isinstance(value, (set, frozenset)):
        return sorted(value, key=repr)
    if hasattr(value, "dtype") and hasattr(value, "tolist"):
        return {"__numpy__": str(value.dtype), "shape": list(getattr(value, "shape", ())), "values": value.tolist()}
    raise UnhashableModelError(f"cannot describe a {type(value).__qualname__} in an FMU cache key")


def code_files(code_dir: Path = PACKAGE_DIR) -> list[Path]:
    """Every file of the FMU package (sources, C templates) and every kaplantools module they import."""
    code_dir = code_dir.resolve()
    files = {p for p in code_dir.rglob("*") if p.is_file() and "__pycache__" not in p.parts and p.suffix != ".pyc"}
    top = code_dir.parent
    pending = sorted(p for p in files if p.suffix == ".py")
    while pending:
        for imported in _imported_modules(pending.pop(), top):
            if imported not in files:
                files.add(imported)
                pending.append(imported)
    return sorted(files)


_FROM_IMPORT = re.compile(r"^[ \t]*from[ \t]+(\.*)([\w.]*)[ \t]+import[ \t]+(\([^)]*\)|[^\n]*)", re.MULTILINE)
_IMPORT = re.compile(r"^[ \t]*import[ \t]+([\w., \t]+)", re.MULTILINE)


def _imported_modules(module: Path, top: Path) -> list[Path]:
    """The files of the ``top`` package (kaplantools) that ``module`` imports, relatively or by name.

    Read with regular expressions rather than parsed (ten times faster); a match inside a string only
    adds a file to the key, which can cost a cache hit but never makes an entry stale."""
    text = module.read_text(encoding="utf-8")
    names = []
    for dots, dotted, imported in _FROM_IMPORT.findall(text):
        if dots:
            base = module.parent
            for _ in range(len(dots) - 1):
                base = base.parent
            parts = list(base.relative_to(top.parent).parts) + (dotted.split(".") if dotted else [])
        else:
            parts = dotted.split(".")
        names.append(parts)
        for alias in imported.strip("()").split(","):
            alias = alias.split("#")[0].split(" as ")[0].strip()
            if alias.isidentifier():
                names.append(parts + [alias])
    for imported in _IMPORT.findall(text):
        names.extend(alias.split(" as ")[0].strip().split(".") for alias in imported.split(","))
    found = []
    for parts in names:
        if not parts or parts[0] != top.name:
            continue
        path = top.parent.joinpath(*parts)
        for candidate in (path.with_suffix(".py"), path / "__init__.py"):
            if candidate.is_file():
                found.append(candidate)
        # The packages on the way are imported too.
        for depth in range(1, len(parts)):
            init = top.parent.joinpath(*parts[:depth], "__init__.py")
            if init.is_file():
                found.append(init)
    return found


def code_fingerprint(code_dir: Path = PACKAGE_DIR) -> str:
    """SHA-256 over the relative names and contents of :func:`code_files`."""
    code_dir = code_dir.resolve()
    digest = hashlib.sha256()
    for path in code_files(code_dir):
        digest.update(str(path.relative_to(code_dir.parent.parent)).encode() + b"\0")
        digest.update(hashlib.sha256(path.read_bytes()).digest())
    return digest.hexdigest()


def code_changed_since_import(code_dir: Path = PACKAGE_DIR,
                              at_import: Mapping[Path, tuple[int, int]] | None = None) -> list[Path]:
    """The Python files of the key (:func:`code_files`) that this process has imported and that changed on
    disk since the FMU route was imported, or that appeared after it.

    A build whose list is not empty is done without the cache: the key describes the files on disk, the
    build runs the code in memory.  A module imported after the change runs the new code and is listed all
    the same; that costs one cache hit and can never store a stale entry."""
    at_import = _SOURCES_AT_IMPORT if at_import is None else at_import
    loaded = {Path(f).resolve() for m in list(sys.modules.values())
              if (f := getattr(m, "__file__", None)) and f.endswith(".py")}
    changed = []
    for path in code_files(code_dir):
        if path.suffix != ".py" or path not in loaded:
            continue  # the C templates and the modules not yet imported are read from disk by the build
        stat = path.stat()
        if at_import.get(path) != (stat.st_mtime_ns, stat.st_size):
            changed.append(path)
    return changed


def tool_versions() -> dict[str, str]:
    """The releases of :data:`TOOL_DISTRIBUTIONS`, the Python version and the machine."""
    versions = {}
    for name in TOOL_DISTRIBUTIONS:
        try:
            versions[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            versions[name] = "not installed"
    versions["python"] = sys.version
    versions["machine"] = f"{platform.system()} {platform.machine()}"
    return versions


def compiler_identity(compiler: str) -> dict[str, str]:
    """The C compiler's resolved path, its ``--version`` banner and the environment variables it reads."""
    resolved = shutil.which(compiler) or compiler
    try:
        banner = subprocess.run([resolved, "--version"], capture_output=True, text=True, timeout=60).stdout
    except OSError as error:
        banner = f"unavailable: {error}"
    return {
        "path": str(Path(resolved).resolve()),
        "version": banner.strip(),
        **{name: os.environ.get(name, "") for name in COMPILER_ENVIRONMENT},
    }


def _warning_category(name: str) -> type[Warning]:
    """The warning class named ``module.qualname`` (UserWarning when it cannot be imported)."""
    module, _, qualname = name.rpartition(".")
    try:
        found = getattr(importlib.import_module(module), qualname)
    except (ImportError, AttributeError, ValueError):
        return UserWarning
    return found if isinstance(found, type) and issubclass(found, Warning) else UserWarning


def _intact(fmu: Path) -> bool:
    try:
        with zipfile.ZipFile(fmu) as zf:
            return "modelDescription.xml" in zf.namelist() and zf.testzip() is None
    except (OSError, zipfile.BadZipFile):
        return False


def _copy_atomically(source: Path, dest: Path) -> None:
    dest.parent.mkdir(parents=True, exist_ok=True)
    tmp = dest.parent / f".{dest.name}.{uuid.uuid4().hex}.part"
    try:
        shutil.copyfile(source, tmp)
        tmp.replace(dest)
    finally:
        tmp.unlink(missing_ok=True)


def log_build(outcome: str, label: str, seconds: float) -> None:
    """Append ``outcome`` (cache, built or uncached), ``label`` and ``seconds`` to ``$KAPLANHYDRO_FMU_BUILD_LOG``."""
    log = os.environ.get(LOG_ENV)
    if not log:
        return
    try:
        with open(log, "a", encoding="utf-8") as handle:  # one short line per write: appends do not interleave
            handle.write(f"{outcome}\t{label}\t{seconds:.3f}\n")
    except OSError as error:
        warnings.warn(f"${LOG_ENV} = {log}: cannot append to it: {error}", stacklevel=3)
