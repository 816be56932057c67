"""Spec strings, message encoding, cassettes (replay and record) and the usage ledger — no network."""

import base64
import re
import io
import json

import numpy as np
import pytest
from PIL import Image

from probeplan.llm import (
    STAGES, ChatModel, Completion, Message, RecordingChat, ReplayChat, chat_model_or_none, create_chat_model,
    parse_llm_spec, to_png,
)
from probeplan.llm.cassette import FORMAT
from probeplan.llm.openai_backend import LOCAL_SERVER_KEY, OpenAIChat
from probeplan.model import ProbeplanError


def write_cassette(path, responses, **extra):
    path.write_text(json.dumps({"format": FORMAT, "responses": responses, **extra}))
    return path


# -------------------------------------------------------------------------------------------- spec strings

def test_offline_is_not_a_chat_model():
    spec = parse_llm_spec("offline")
    assert spec.is_offline and chat_model_or_none("offline") is None
    with pytest.raises(ProbeplanError, match="offline selects the deterministic stages"):
        create_chat_model("offline")


def test_openai_specs(monkeypatch):
    monkeypatch.delenv("PROBEPLAN_MODEL", raising=False)
    assert parse_llm_spec("openai").target == "gpt-4o"
    assert parse_llm_spec("openai:").target == "gpt-4o"
    s = parse_llm_spec("openai:qwen2.5vl:7b?temperature=0&top_p_images=0.05&retries=1")
    assert (s.backend, s.target) == ("openai", "qwen2.5vl:7b")
    assert s.options == {"temperature": "0", "top_p_images": "0.05", "retries": "1"}
    monkeypatch.setenv("PROBEPLAN_MODEL", "llava")
    assert parse_llm_spec("openai").target == "llava"


def test_record_specs(monkeypatch):
    monkeypatch.delenv("PROBEPLAN_MODEL", raising=False)
    s = parse_llm_spec("record:out/run.json")
    assert (s.target, s.inner.backend, s.inner.target) == ("out/run.json", "openai", "gpt-4o")
    s = parse_llm_spec("record:a=b.json=openai:gpt-4o-mini?temperature=0.5")
    assert s.target == "a=b.json" and s.inner.target == "gpt-4o-mini" and s.inner.options == {"temperature": "0.5"}
    assert parse_llm_spec("record:x.json=replay:y.json").inner.backend == "replay"


@pytest.mark.parametrize("bad, message", [
    ("gpt-4o", "unknown --llm value 'gpt-4o'"),
    ("replay:", "replay needs a cassette file"),
    ("record:", "record needs a cassette file"),
    ("record:x.json=offline", "record wraps openai:MODEL or replay:FILE"),
    ("openai:gpt-4o?temprature=0", "unknown option 'temprature=0'"),
    ("openai:gpt-4o?retries=lots", "option retries must be an integer"),
])
def test_bad_specs_are_one_line_errors(bad, message):
    with pytest.raises(ProbeplanError, match=message.replace("?", r"\?")):
        parse_llm_spec(bad)


def test_openai_needs_a_key_or_a_base_url(monkeypatch):
    monkeypatch.delenv("OPENAI_API_KEY", raising=False)
    monkeypatch.delenv("OPENAI_BASE_URL", raising=False)
    with pytest.raises(ProbeplanError, match="needs OPENAI_API_KEY, or OPENAI_BASE_URL"):
        create_chat_model("openai:gpt-4o")
    monkeypatch.setenv("OPENAI_BASE_URL", "http://127.0.0.1:9/v1")
    m = create_chat_model("openai:local?temperature=0.0&top_p=0.5&timeout=3")
    assert isinstance(m, OpenAIChat) and m.base_url == "http://127.0.0.1:9/v1"
    assert m._client.api_key == LOCAL_SERVER_KEY
    assert (m.sampling.temperature, m.sampling.top_p_text, m.sampling.top_p_images) == (0.0, 0.5, 0.5)


def test_paper_sampling_defaults(monkeypatch):
    monkeypatch.setenv("OPENAI_API_KEY", "sk-test")
    m = create_chat_model("openai:gpt-4o")
    text_req = m._request([Message.user("hi")], images_present=False)
    img_req = m._request([Message.user("look", np.zeros((2, 2, 3), np.uint8))], images_present=True)
    assert (text_req["temperature"], text_req["top_p"]) == (0.2, 0.7)
    assert (img_req["temperature"], img_req["top_p"]) == (0.2, 0.1)
    assert "max_tokens" not in text_req


# ------------------------------------------------------------------------------------------------- messages

def test_images_become_png_data_url_parts():
    arr = np.zeros((4, 5, 3), np.uint8)
    arr[1, 2] = (255, 0, 0)
    msg = Message.user("Image 1, before:", arr, "Image 2, float:", np.ones((3, 3)) * 0.5)
    wire = msg.to_openai()
    assert [p["type"] for p in wire["content"]] == ["text", "image_url", "text", "image_url"]
    url = wire["content"][1]["image_url"]["url"]
    assert url.startswith("data:image/png;base64,")
    back = np.asarray(Image.open(io.BytesIO(base64.b64decode(url.split(",", 1)[1]))))
    assert back.shape == (4, 5, 3) and tuple(back[1, 2]) == (255, 0, 0)
    assert Message.user("just text").to_openai() == {"role": "user", "content": "just text"}
    assert msg.summary() == {"role": "user", "text": "Image 1, before:\nImage 2, float:", "images": 2}


def test_image_inputs_png_bytes_jpeg_bytes_and_bad_ones():
    png = to_png(np.zeros((2, 2, 3), np.uint8))
    assert to_png(png.data) == png
    buf = io.BytesIO()
    Image.new("RGB", (3, 2)).save(buf, format="JPEG")
    assert to_png(buf.getvalue()).data.startswith(b"\x89PNG")
    with pytest.raises(ProbeplanError, match="neither PNG"):
        to_png(b"not an image")
    with pytest.raises(ProbeplanError, match="not shape"):
        to_png(np.zeros((2, 2, 2)))


# ------------------------------------------------------------------------------------------------ cassettes

def test_replay_answers_in_order_per_stage_and_names_the_stage_that_runs_out(tmp_path):
    path = write_cassette(tmp_path / "c.json", {"probe": ["a", "b"], "predicates": ["p"]})
    m = create_chat_model(f"replay:{path}")
    assert isinstance(m, ReplayChat)
    assert m.complete("probe", [Message.user("q")]).text == "a"
    assert m.complete("predicates", [Message.user("q")]).text == "p"
    assert m.complete("probe", [Message.user("q")]).text == "b"
    with pytest.raises(ProbeplanError, match="no answer left for stage 'probe' \\(it holds 2, all used\\)"):
        m.complete("probe", [Message.user("q")])
    with pytest.raises(ProbeplanError, match="no answer left for stage 'goal_state' \\(it holds 0"):
        m.complete("goal_state", [Message.user("q")])
    assert m.usage.to_dict()["by_stage"]["probe"]["calls"] == 2


def test_unknown_stage_names_are_refused(tmp_path):
    m = ReplayChat(write_cassette(tmp_path / "c.json", {}))
    with pytest.raises(ProbeplanError, match="unknown language-model stage 'planning'"):
        m.complete("planning", [Message.user("q")])


@pytest.mark.parametrize("content, message", [
    ("{not json", "is not JSON"),
    ('{"format": "vcr/2", "responses": {}}', "format is 'vcr/2'"),
    ('{"format": "probeplan-cassette/1", "responses": {"probe": "one"}}', "must map each stage to a list"),
])
def test_bad_cassettes(tmp_path, content, message):
    p = tmp_path / "c.json"
    p.write_text(content)
    with pytest.raises(ProbeplanError, match=message):
        ReplayChat(p)
    with pytest.raises(ProbeplanError, match="does not exist"):
        ReplayChat(tmp_path / "missing.json")


class Scripted(ChatModel):
    """A live-model stand-in that answers from a list and reports token counts."""

    spec = "scripted:test"

    def __init__(self, answers):
        super().__init__()
        self.answers = list(answers)

    def _complete(self, stage, messages, *, images_present):
        return Completion(self.answers.pop(0), tokens_in=10 * len(messages), tokens_out=5, model="scripted")


def test_record_writes_every_exchange_atomically_and_replays_identically(tmp_path):
    path = tmp_path / "sub" / "rec.json"
    rec = RecordingChat(path, Scripted(["one", "two", "three"]))
    rec.complete("name_objects", [Message.user("describe", np.zeros((2, 2, 3), np.uint8))])
    first = json.loads(path.read_text())           # written after the first answer already
    assert first["responses"] == {"name_objects": ["one"]}
    rec.complete("name_objects", [Message.user("describe"), Message.assistant("one"), Message.user("name")])
    rec.complete("probe", [Message.user("probe")])
    data = json.loads(path.read_text())
    assert data["format"] == FORMAT and data["responses"] == {"name_objects": ["one", "two"], "probe": ["three"]}
    ex = data["exchanges"][0]
    assert (ex["stage"], ex["n"], ex["tokens_in"], ex["messages"][0]["images"]) == ("name_objects", 0, 10, 1)
    assert [p.name for p in path.parent.iterdir()] == ["rec.json"]   # no temporary file left behind
    replay = ReplayChat(path)
    assert [replay.complete("name_objects", []).text, replay.complete("name_objects", []).text,
            replay.complete("probe", []).text] == ["one", "two", "three"]
    assert replay.usage_report()["tokens_in"] == rec.usage.tokens_in == 10 + 30 + 10
    assert rec.usage_report()["backend"] == "record:" + str(path) + "=scripted:test"


def test_record_wraps_replay_by_spec(tmp_path):
    src = write_cassette(tmp_path / "src.json", {"goal_state": ["table"]})
    out = tmp_path / "out.json"
    m = create_chat_model(f"record:{out}=replay:{src}")
    assert m.complete("goal_state", [Message.user("q")]).text == "table"
    assert json.loads(out.read_text())["responses"] == {"goal_state": ["table"]}


def test_usage_ledger_report_shape(tmp_path):
    m = Scripted(["a", "b", "c"])
    m.complete("probe", [Message.user("q")])
    m.complete("probe", [Message.user("q"), Message.assistant("a"), Message.user("r")])
    m.complete("goal_state", [Message.user("q")])
    m.usage.correction("probe")
    r = m.usage_report()
    prices = r.pop("prices")
    assert prices["currency"] == "USD" and prices["source"].startswith("probeplan/data/llm_prices.yaml")
    # the scripted model has no price: its calls are counted but not priced
    assert r == {"backend": "scripted:test", "calls": 3, "tokens_in": 50, "tokens_out": 15, "corrections": 1,
                 "cost_usd": 0.0, "unpriced_calls": 3, "unpriced_models": ["scripted"],
                 "by_stage": {"probe": {"calls": 2, "tokens_in": 40, "tokens_out": 10, "corrections": 1,
                                        "cost_usd": 0.0, "unpriced_calls": 2},
                              "goal_state": {"calls": 1, "tokens_in": 10, "tokens_out": 5, "corrections": 0,
                                             "cost_usd": 0.0, "unpriced_calls": 1}}}
    assert set(r["by_stage"]) <= set(STAGES)


@pytest.mark.parametrize("url, message", [
    ("localhost:8000/v1", "must start with http:// or https://"),
    ("http://[::1", "cannot use the openai endpoint"),
])
def test_a_malformed_base_url_is_a_one_line_error(monkeypatch, url, message):
    monkeypatch.delenv("OPENAI_API_KEY", raising=False)
    monkeypatch.setenv("OPENAI_BASE_URL", url)
    with pytest.raises(ProbeplanError, match=re.escape(message)):
        create_chat_model("openai:local")
