"""What a language-model run leaves behind: the transcript of every call, its cost, and, when a stage
fails, run.json and the report all the same (exit 4). End to end through the CLI, against a loopback
OpenAI-compatible server and with replay cassettes."""

import json
import re
from pathlib import Path

import pytest

from test_llm_http import ChatServer

from probeplan.llm.pricing import load_prices
from probeplan.llm.transcript import read_transcript

CASSETTES = Path(__file__).parent / "fixtures" / "cassettes"
APPENDIX = CASSETTES / "paper_appendix.json"
STAGES = ["--naming", "llm", "--probing", "robot", "--domain", "llm", "--planner", "llm", "--quiet"]


@pytest.fixture
def server(monkeypatch):
    s = ChatServer()
    monkeypatch.delenv("OPENAI_API_KEY", raising=False)
    monkeypatch.delenv("PROBEPLAN_PRICES", raising=False)
    monkeypatch.setenv("OPENAI_BASE_URL", s.url)
    yield s
    s.close()


def _run(cli, tmp_path, llm, name="run", *extra):
    return cli("run", "--instance", "15", *STAGES, "--llm", llm, "--kb", str(tmp_path / f"{name}.sqlite"),
               "--out", str(tmp_path / name), *extra)


def _report_cost(out: Path) -> float:
    m = re.search(r"Cost of the run: ([0-9.]+) US dollars", (out / "report.md").read_text())
    assert m, "the report states the run's cost"
    return float(m.group(1))


def test_a_server_that_answers_hello_fails_the_run_at_naming_and_keeps_everything(server, cli, tmp_path):
    server.behaviours = [("ok", "hello", 1000, 20)] * 10
    code, out, err = _run(cli, tmp_path, "openai:gpt-4o?timeout=5&retries=0")
    assert code == 4
    line = err.strip().splitlines()[-1]
    assert line.startswith("probeplan: error: stage name_objects: no usable answer after 3 attempt(s)")
    assert "run.json and the report are in" in line
    d = json.loads((tmp_path / "run" / "run.json").read_text())
    assert (d["status"], d["failed_stage"], d["success"]) == ("failed", "name_objects", False)
    assert "no object list found" in d["error"]
    # every call the server saw is counted, priced and in the transcript
    calls = len(server.requests)
    assert calls == 4 and d["llm"]["calls"] == calls and d["llm"]["tokens_in"] == 1000 * calls
    price = load_prices().models["gpt-4o"]
    assert d["llm"]["cost_usd"] == pytest.approx(calls * (1000 * price.input + 20 * price.output) / 1e6)
    entries = read_transcript(tmp_path / "run" / "llm" / "transcript.jsonl")
    assert len(entries) == calls and all(e["answer"] == "hello" for e in entries)
    assert _report_cost(tmp_path / "run") == pytest.approx(sum(e["cost_usd"] for e in entries), abs=1e-6)
    html = (tmp_path / "run" / "report.html").read_text()
    assert "run failed" in html and "name_objects" in html and "<details" in html


def test_the_appendix_answers_over_http_every_call_in_the_transcript_and_the_cost_is_its_sum(server, cli, tmp_path):
    recording = tmp_path / "recorded.json"
    code, _, err = _run(cli, tmp_path, f"record:{recording}=replay:{APPENDIX}", "replayed")
    assert code == 0, err
    exchanges = json.loads(recording.read_text())["exchanges"]
    server.behaviours = [("ok", e["answer"], 1500 + 10 * i, 200 + i) for i, e in enumerate(exchanges)]

    code, out, err = _run(cli, tmp_path, "openai:gpt-4o?timeout=5&retries=0", "live", "--json")
    assert code == 0, err
    d = json.loads(out)
    assert d["validation"]["success"] is True and d["replans"] == 1
    entries = read_transcript(Path(d["files"]["llm_transcript"]))
    assert len(entries) == len(server.requests) == d["llm"]["calls"] == len(exchanges)
    assert [e["stage"] for e in entries] == [e["stage"] for e in exchanges]
    # each entry: what was sent (as the server received it), the answer, tokens, latency and cost
    for e, request in zip(entries, server.requests):
        sent = request["body"]["messages"]
        assert [m["role"] for m in e["messages"]] == [m["role"] for m in sent]
        assert e["answer"] is not None and e["latency_s"] > 0 and e["tokens_in"] >= 1500
    images = [p["image"] for e in entries for m in e["messages"] for p in m["parts"] if "image" in p]
    assert images and all((tmp_path / "live" / rel).is_file() for rel in images)
    total = sum(e["cost_usd"] for e in entries)
    assert d["llm"]["cost_usd"] == pytest.approx(total, abs=1e-6) and total > 0
    assert _report_cost(tmp_path / "live") == pytest.approx(total, abs=1e-6)
    html = (tmp_path / "live" / "report.html").read_text()
    for stage in ("name_objects", "probe", "actions", "initial_state", "replan_plan"):
        assert f"<summary>{stage}:" in html


def test_an_exhausted_cassette_names_the_stage_and_why_the_last_answer_was_rejected(cli, tmp_path):
    data = json.loads(APPENDIX.read_text())
    data["responses"]["initial_state"] = data["responses"]["initial_state"][:1]     # no correction left
    short = tmp_path / "short.json"
    short.write_text(json.dumps(data))
    code, _, err = _run(cli, tmp_path, f"replay:{short}")
    assert code == 4
    d = json.loads((tmp_path / "run" / "run.json").read_text())
    assert d["failed_stage"] == "initial_state"
    assert "no answer left for stage 'initial_state'" in d["error"]
    assert "the answer before was rejected: it names object(s) that are not in the scene: red_3D_cuboid, " \
           "green_3D_cylinder" in d["error"]
    entries = read_transcript(tmp_path / "run" / "llm" / "transcript.jsonl")
    # the call that found the cassette empty is in the transcript too, with its error and no answer
    assert entries[-1]["stage"] == "initial_state" and entries[-1]["answer"] is None
    assert "no answer left" in entries[-1]["error"]
    assert len(d["objects"]) == 6 and d["llm"]["calls"] == len(entries) - 1
    assert "initial_state" in err.splitlines()[-1]


def test_unused_answers_of_a_cassette_are_a_warning(cli, tmp_path):
    data = json.loads(APPENDIX.read_text())
    data["responses"]["replan_plan"].append("an answer nobody asks for")
    data["responses"]["goal_state"].append("another")
    longer = tmp_path / "longer.json"
    longer.write_text(json.dumps(data))
    code, _, _ = _run(cli, tmp_path, f"replay:{longer}", "run", "--json")
    assert code == 0
    d = json.loads((tmp_path / "run" / "run.json").read_text())
    assert any("2 answer(s) of the cassette were never used (goal_state: 1, replan_plan: 1)" in w
               for w in d["warnings"])
    assert "never used" in (tmp_path / "run" / "report.md").read_text()


def test_the_price_table_can_be_overridden_and_a_bad_one_is_one_line(server, cli, tmp_path, monkeypatch):
    prices = tmp_path / "prices.yaml"
    prices.write_text("models:\n  my-model: {input: 1000, output: 2000}\n")
    monkeypatch.setenv("PROBEPLAN_PRICES", str(prices))
    server.behaviours = [("ok", "hello", 10, 1)] * 10
    code, _, _ = _run(cli, tmp_path, "openai:my-model?timeout=5&retries=0")
    assert code == 4
    d = json.loads((tmp_path / "run" / "run.json").read_text())
    assert d["llm"]["cost_usd"] == pytest.approx(d["llm"]["calls"] * (10 * 1000 + 1 * 2000) / 1e6)
    assert str(prices) in d["llm"]["prices"]["source"]

    prices.write_text("models:\n  my-model: {input: cheap}\n")
    code, _, err = _run(cli, tmp_path, "openai:my-model?timeout=5&retries=0", "bad")
    assert code == 2 and err.strip().startswith("probeplan: error: price table")
    assert len(err.strip().splitlines()) == 1 and not (tmp_path / "bad" / "run.json").exists()


def test_prices_by_model_name_prefix_and_unpriced_models():
    table = load_prices()
    assert table.price("gpt-4o-2024-08-06")[0] == "gpt-4o"
    assert table.price("gpt-4o-mini-2024-07-18")[0] == "gpt-4o-mini"
    assert table.price("openai:gpt-4o")[0] == "gpt-4o"
    assert table.cost("qwen2.5vl:7b", 100, 10) is None and table.cost("qwen2.5vl:7b", 0, 0) == 0.0


def test_answers_that_contradict_the_measurement_are_warnings(cli, tmp_path):
    """The model reads the yellow sponge's probe as plastic: the measured prober disagrees (a warning), and the
    cassette's initial state, which calls it compressible, is then sent back (a warning too) until the
    cassette runs out; the failed run keeps both warnings."""
    data = json.loads((CASSETTES / "instance15.json").read_text())
    data["responses"]["probe"][1] = data["responses"]["probe"][1].replace("is_compressible", "is_plastic")
    changed = tmp_path / "plastic.json"
    changed.write_text(json.dumps(data))
    code, _, _ = _run(cli, tmp_path, f"replay:{changed}")
    assert code == 4
    d = json.loads((tmp_path / "run" / "run.json").read_text())
    assert d["failed_stage"] == "initial_state"
    assert "yellow_3D_cuboid: robot decided is_plastic, but the measured prober reads is_compressible from the " \
           "same probe; the run uses is_plastic" in d["warnings"]
    told = "initial_state: the model gave yellow_3D_cuboid is_compressible=True, but its properties"
    assert any(w.startswith(told) for w in d["warnings"])
    assert "is_plastic" in (tmp_path / "run" / "report.md").read_text()
