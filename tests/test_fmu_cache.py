"""The persistent FMU cache (kaplantools/fmu/cache.py): a hit only for the very same inputs, never a stale FMU.

Each test uses its own cache folder and a one-state model written here, so that a build takes about a
second; which builds were served from the cache is read from $KAPLANHYDRO_FMU_BUILD_LOG.
"""
from __future__ import annotations

import os
import shutil
import subprocess
import sys
import textwrap
import zipfile
from pathlib import Path
from typing import Callable

import pytest
from fmpy import read_model_description

from kaplantools.fmu import cache as fmu_cache
from kaplantools.fmu.cache import CACHE_ENV, LOG_ENV, FmuCache, build_key, code_files, code_fingerprint, default_cache
from kaplantools.fmu.dae import load_dae_source
from kaplantools.fmu.user_model import build_user_fmu
from kaplantools.paths import REPO_ROOT

DECAY = "model Decay\n  parameter Real k = {k};\n  Real x(start = 1, fixed = true);\nequation\n  der(x) = -k*x;\nend Decay;\n"


def _outcomes(log: Path) -> list[str]:
    return [line.split("\t")[0] for line in log.read_text().splitlines()] if log.is_file() else []


def _start_of_k(fmu: Path) -> float:
    return float(next(v.start for v in read_model_description(str(fmu)).modelVariables if v.name == "k"))


@pytest.fixture
def log(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    path = tmp_path / "builds.log"
    monkeypatch.setenv(LOG_ENV, str(path))
    return path


def test_an_unchanged_model_is_served_from_the_cache_and_an_edited_one_is_rebuilt(tmp_path: Path, log: Path) -> None:
    store = FmuCache(tmp_path / "cache")
    model = tmp_path / "Decay.mo"
    model.write_text(DECAY.format(k=1.0))
    first = build_user_fmu(model, "Decay", tmp_path / "a", cache=store)
    again = build_user_fmu(model, "Decay", tmp_path / "b", cache=store)
    assert _outcomes(log) == ["built", "cache"]
    assert again.read_bytes() == first.read_bytes()
    # The file itself is part of the key: a new default of k is a new FMU, never the cached one.
    model.write_text(DECAY.format(k=2.5))
    edited = build_user_fmu(model, "Decay", tmp_path / "c", cache=store)
    assert _outcomes(log) == ["built", "cache", "built"]
    assert (_start_of_k(first), _start_of_k(edited)) == (1.0, 2.5)
    assert len(list(store.directory.glob("*.fmu"))) == 2
    # A damaged entry (renames are atomic, so only a disk fault or a hand edit makes one) is rebuilt.
    entry = next(p for p in store.directory.glob("*.fmu") if p.read_bytes() == edited.read_bytes())
    entry.write_bytes(entry.read_bytes()[: entry.stat().st_size // 2])
    repaired = build_user_fmu(model, "Decay", tmp_path / "d", cache=store)
    assert _outcomes(log) == ["built", "cache", "built", "built"]
    with zipfile.ZipFile(repaired) as zf:
        assert zf.testzip() is None
    assert entry.read_bytes() == repaired.read_bytes() and _start_of_k(repaired) == 2.5


def test_the_key_changes_with_the_identifier_the_experiment_the_tools_and_the_compiler(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    dae = load_dae_source(DECAY.format(k=1.0), "Decay")
    cc = shutil.which("cc") or shutil.which("gcc")
    base = build_key(dae, "Decay", {"Tolerance": 1e-6}, cc)
    assert build_key(load_dae_source(DECAY.format(k=1.0), "Decay"), "Decay", {"Tolerance": 1e-6}, cc) == base
    assert build_key(load_dae_source(DECAY.format(k=1.5), "Decay"), "Decay", {"Tolerance": 1e-6}, cc) != base
    assert build_key(dae, "Other", {"Tolerance": 1e-6}, cc) != base
    assert build_key(dae, "Decay", {"Tolerance": 1e-8}, cc) != base
    assert build_key(dae, "Decay", {"Tolerance": 1e-6, "StopTime": 2.0}, cc) != base
    # Another compiler: a wrapper that calls the same gcc but reports another version.
    fake = tmp_path / "cc"
    fake.write_text(f'#!/bin/sh\n[ "$1" = --version ] && {{ echo "cc 99.0"; exit 0; }}\nexec {cc} "$@"\n')
    fake.chmod(0o755)
    assert build_key(dae, "Decay", {"Tolerance": 1e-6}, str(fake)) != base
    with monkeypatch.context() as m:
        m.setenv("CPATH", str(tmp_path))
        assert build_key(dae, "Decay", {"Tolerance": 1e-6}, cc) != base
    for tool in ("rumoca", "casadi", "fmpy", "numpy"):
        real = fmu_cache.metadata.version
        with monkeypatch.context() as m:
            m.setattr(fmu_cache.metadata, "version", lambda name, t=tool: "0.0.0" if name == t else real(name))
            assert build_key(dae, "Decay", {"Tolerance": 1e-6}, cc) != base, tool
    with monkeypatch.context() as m:
        m.setattr(fmu_cache.sys, "version", "2.7.18")
        assert build_key(dae, "Decay", {"Tolerance": 1e-6}, cc) != base


def test_the_key_covers_every_file_of_the_compiler_and_the_modules_it_imports(tmp_path: Path) -> None:
    files = {p.relative_to(REPO_ROOT).as_posix() for p in code_files()}
    package = REPO_ROOT / "kaplantools" / "fmu"
    shipped = {p.relative_to(REPO_ROOT).as_posix() for p in package.rglob("*")
               if p.is_file() and "__pycache__" not in p.parts}
    assert shipped <= files
    assert {"kaplantools/fmu/wrapper.c", "kaplantools/fmu/rosenbrock.inc", "kaplantools/fmu/build.py",
            "kaplantools/library.py", "kaplantools/paths.py"} <= files
    # A copy of the code has the same fingerprint; editing any one of its files changes it.
    copy = tmp_path / "kaplantools"
    shutil.copytree(REPO_ROOT / "kaplantools", copy, ignore=shutil.ignore_patterns("__pycache__"))
    original = code_fingerprint(copy / "fmu")
    assert original == code_fingerprint(package)
    for name in ("fmu/wrapper.c", "fmu/rosenbrock.inc", "fmu/codegen.py", "library.py"):
        edited = copy / name
        text = edited.read_bytes()
        edited.write_bytes(text + b"\n")
        assert code_fingerprint(copy / "fmu") != original, name
        edited.write_bytes(text)
    assert code_fingerprint(copy / "fmu") == original


def test_every_module_a_build_loads_is_in_the_key(tmp_path: Path) -> None:
    """Independent of the import scan: the kaplantools modules a fresh interpreter has loaded after a build."""
    script = textwrap.dedent(f"""
        import sys
        from pathlib import Path
        from kaplantools.fmu.build import build_fmu_from_dae
        from kaplantools.fmu.dae import load_dae_source
        from kaplantools.fmu.user_model import build_user_fmu
        build_fmu_from_dae(load_dae_source({DECAY.format(k=1.0)!r}, "Decay"), Path({str(tmp_path)!r}), cache=False)
        for name, module in sorted(sys.modules.items()):
            if name.split(".")[0] == "kaplantools" and getattr(module, "__file__", None):
                print(module.__file__)
    """)
    proc = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, cwd=REPO_ROOT,
                          env={**os.environ, "PYTHONPATH": str(REPO_ROOT)}, timeout=300)
    assert proc.returncode == 0, proc.stderr
    loaded = {Path(line).resolve() for line in proc.stdout.splitlines()}
    assert loaded, proc.stdout
    assert loaded <= set(code_files()), sorted(map(str, loaded - set(code_files())))


def test_a_process_whose_imported_code_changed_on_disk_builds_without_the_cache(tmp_path: Path) -> None:
    """The key hashes the code on disk; a process that imported the route before an edit runs the old code.

    A copy of kaplantools imports the route, one of its imported modules is edited, and the build must then
    neither read nor store an entry (the cache folder stays empty, the build log says ``uncached``)."""
    copy = tmp_path / "code"
    shutil.copytree(REPO_ROOT / "kaplantools", copy / "kaplantools", ignore=shutil.ignore_patterns("__pycache__"))
    (copy / "KaplanHydro").symlink_to(REPO_ROOT / "KaplanHydro")  # the licence notices every FMU carries
    log = tmp_path / "builds.log"
    script = textwrap.dedent(f"""
        import warnings
        from pathlib import Path
        from kaplantools.fmu.build import build_fmu_from_dae
        from kaplantools.fmu.cache import FmuCache, code_changed_since_import
        from kaplantools.fmu.dae import load_dae_source
        assert code_changed_since_import() == []
        edited = Path({str(copy / "kaplantools" / "fmu" / "codegen.py")!r})
        edited.write_text(edited.read_text() + "\\n# edited after the import\\n")
        print("changed:", [p.name for p in code_changed_since_import()])
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            build_fmu_from_dae(load_dae_source({DECAY.format(k=1.0)!r}, "Decay"), Path({str(tmp_path / "out")!r}),
                               cache=FmuCache(Path({str(tmp_path / "cache")!r})))
        print("warned:", any("changed on disk since this process imported it" in str(w.message) for w in caught))
    """)
    proc = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, cwd=tmp_path, timeout=300,
                          env={**os.environ, "PYTHONPATH": str(copy), LOG_ENV: str(log)})
    assert proc.returncode == 0, proc.stderr
    assert "changed: ['codegen.py']" in proc.stdout and "warned: True" in proc.stdout, proc.stdout
    assert _outcomes(log) == ["uncached"]
    assert not list((tmp_path / "cache").glob("*.fmu"))
    assert (tmp_path / "out" / "Decay.fmu").is_file()


def test_concurrent_builds_of_one_model_build_it_once_and_both_get_it(tmp_path: Path) -> None:
    model = tmp_path / "Decay.mo"
    model.write_text(DECAY.format(k=3.0))
    log = tmp_path / "builds.log"
    env = {**os.environ, CACHE_ENV: str(tmp_path / "cache"), LOG_ENV: str(log), "PYTHONPATH": str(REPO_ROOT)}
    procs = [subprocess.Popen([sys.executable, str(REPO_ROOT / "scripts" / "build_fmus.py"), "--file", str(model),
                               "--out", str(tmp_path / f"out{i}"), "Decay"], env=env, cwd=REPO_ROOT,
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True) for i in range(2)]
    for proc in procs:
        out, err = proc.communicate(timeout=300)
        assert proc.returncode == 0, err
    assert sorted(_outcomes(log)) == ["built", "cache"]
    entries = list((tmp_path / "cache").glob("*.fmu"))
    assert len(entries) == 1 and not list((tmp_path / "cache").glob("*.part"))
    for i in range(2):
        fmu = tmp_path / f"out{i}" / "Decay.fmu"
        assert fmu.read_bytes() == entries[0].read_bytes()
        assert _start_of_k(fmu) == 3.0


def test_without_a_cache_nothing_is_stored(tmp_path: Path, log: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv(CACHE_ENV, "off")
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
    model = tmp_path / "Decay.mo"
    model.write_text(DECAY.format(k=1.0))
    assert build_user_fmu(model, "Decay", tmp_path / "a").is_file()
    assert _outcomes(log) == ["uncached"]
    assert not (tmp_path / "xdg").exists()


def test_the_cache_folder_comes_from_the_environment(tmp_path: Path) -> None:
    assert default_cache({CACHE_ENV: str(tmp_path)}) == FmuCache(tmp_path)
    for off in ("off", "0", "no", "false", "OFF"):
        assert default_cache({CACHE_ENV: off}) is None
    assert default_cache({"XDG_CACHE_HOME": str(tmp_path)}) == FmuCache(tmp_path / "kaplanhydro" / "fmus")
    assert default_cache({}) == FmuCache(Path.home() / ".cache" / "kaplanhydro" / "fmus")


def test_entries_unused_for_a_month_are_pruned_and_used_ones_kept(tmp_path: Path) -> None:
    store = FmuCache(tmp_path)
    old, recent = tmp_path / f"{'a' * 64}.fmu", tmp_path / f"{'b' * 64}.fmu"
    for path in (old, recent, old.with_suffix(".lock")):
        path.write_bytes(b"x")
    month = 31 * 86400.0
    os.utime(old, (old.stat().st_atime - month, old.stat().st_mtime - month))
    os.utime(old.with_suffix(".lock"), (old.stat().st_atime, old.stat().st_mtime))
    assert sorted(store.prune()) == sorted([old, old.with_suffix(".lock")])
    assert recent.is_file() and not old.exists()


def test_a_hit_gives_the_warnings_of_the_build_again(tmp_path: Path, log: Path) -> None:
    from kaplantools.fmu.build import build_fmu_from_dae
    from kaplantools.fmu.initialization import UnderdeterminedStartWarning

    # Nothing fixes x: the build completes the start with x's start value and says so (Modelica 8.6).
    source = "model Free Real x(start=2); equation der(x) = -x; end Free;"
    store = FmuCache(tmp_path / "cache")
    for folder in ("a", "b"):
        with pytest.warns(UnderdeterminedStartWarning, match="leave 1 state.*: x"):
            build_fmu_from_dae(load_dae_source(source, "Free"), tmp_path / folder, cache=store)
    assert _outcomes(log) == ["built", "cache"]


def _tiny_fmu(path: Path, text: str) -> Path:
    """A zip that passes the cache's integrity check (the lock test needs no real build)."""
    with zipfile.ZipFile(path, "w") as zf:
        zf.writestr("modelDescription.xml", text)
    return path


def test_a_second_build_of_a_key_waits_on_its_lock_and_then_takes_the_entry(tmp_path: Path) -> None:
    """What two pytest-xdist workers that need the same FMU do: the one that holds the key's lock builds,
    the other blocks on the lock (it does not build) and copies the entry once the lock is released.
    A lock of another key does not block (one lock per key, not one for the cache)."""
    import threading

    store = FmuCache(tmp_path / "cache")
    key, other = "c" * 64, "d" * 64
    built: list[str] = []

    def build(name: str) -> Callable[[], Path]:
        def run() -> Path:
            built.append(name)
            return _tiny_fmu(tmp_path / f"{name}.fmu", name)
        return run

    result: dict[str, Path] = {}
    waiter = threading.Thread(target=lambda: result.update(
        path=store.get_or_build(key, tmp_path / "out" / "M.fmu", build("waiter"), "M")))
    with store.lock(key):
        waiter.start()
        waiter.join(2.0)
        assert waiter.is_alive() and built == [], "the second build did not wait for the key's lock"
        # Meanwhile another key is built at once.
        assert store.get_or_build(other, tmp_path / "out" / "N.fmu", build("other"), "N").is_file()
        assert built == ["other"]
        store.store(key, _tiny_fmu(tmp_path / "holder.fmu", "holder"))
    waiter.join(60.0)
    assert not waiter.is_alive()
    assert built == ["other"]  # the waiter took the holder's entry instead of building
    assert result["path"].read_bytes() == (tmp_path / "holder.fmu").read_bytes()
