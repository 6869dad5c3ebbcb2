"""OMEdit's communication log read as data (kaplantools.omedit.log), without OMEdit: a log written here in
OMEdit's format (command and time stamp, reply and time stamp, then ``#s#; <s>; <total>; '<command>'``)."""
from __future__ import annotations

from pathlib import Path

from kaplantools.omedit.log import CommunicationLog, messages


def _entry(command: str, reply: str) -> str:
    return f"{command} 19:00:00:001\n{reply} 19:00:00:002\n#s#; 0.001000; 0.001000; '{command}'\n\n"


def test_marks_cut_the_log_into_steps_and_a_call_under_way_is_seen(tmp_path: Path) -> None:
    folder = tmp_path / "OpenModelica_user" / "OMEdit"
    folder.mkdir(parents=True)
    path = folder / "omeditcommunication.log"
    log = CommunicationLog(tmp_path)
    assert log.mark() == 0 and log.since(0) == [] and not log.in_call()

    path.write_text(_entry('loadFile("/x/KaplanHydro/package.mo")', "true"), encoding="utf-8")
    mark = log.mark()
    assert [c.command for c in log.since(0)] == ['loadFile("/x/KaplanHydro/package.mo")']
    assert log.since(mark) == [] and not log.in_call()

    with path.open("a", encoding="utf-8") as f:  # a check that reports one message, then a call under way
        f.write(_entry('checkModel("A.B")', '"Check of A.B completed successfully."'))
        f.write(_entry("errors:=getMessagesStringInternal()", "1"))
        f.write(_entry("currentError:=errors[1]", ""))
        f.write(_entry("currentError.message", '"Variable \\"x\\" is unused."'))
        f.write(_entry("currentError.level", "OpenModelica.Scripting.ErrorLevel.warning"))
        f.write(_entry("currentError.kind", "OpenModelica.Scripting.ErrorKind.translation"))
        f.write(_entry("currentError.info.filename", '"/x/KaplanHydro/A.mo"'))
        f.write('getModelInstance("A.B","__NoContext","",false) 19:00:01:000\n')
    assert log.in_call()  # the log stops growing during a long call: not the quiet of an idle compiler
    calls = log.since(mark)
    assert calls[0].command == 'checkModel("A.B")' and calls[0].reply.startswith('"Check of A.B')
    assert not any(c.command.startswith("getModelInstance") for c in calls)  # not complete yet
    (message,) = messages(calls)
    assert (message.level, message.kind, message.text) == ("warning", "translation", 'Variable "x" is unused.')
    assert message.concerns("KaplanHydro") and not message.concerns("Modelica.Blocks")

    with path.open("a", encoding="utf-8") as f:
        f.write('{"name":"A.B"} 19:00:01:500\n#s#; 0.500000; 0.508000; \'getModelInstance("A.B")\'\n\n')
    assert not log.in_call()
    assert log.since(mark)[-1].command.startswith('getModelInstance("A.B"')
