"""The openai backend over real HTTP, against a local chat-completions server in a thread.

The server plays a script of behaviours (answer, slow answer, error status), so
the real SDK meets timeouts, 429s and 500s; timeouts and backoff are tiny.
"""

import json
import threading
import time
from http.server import BaseHTTPRequestHandler

import numpy as np
import pytest

from loopback import base_url, start_server, stop_server
from probeplan.llm import Message, create_chat_model, name_objects
from probeplan.llm.openai_backend import LOCAL_SERVER_KEY
from probeplan.model import ProbeplanError


class ChatServer:
    """A chat-completions endpoint on 127.0.0.1 that answers from a list of behaviours."""

    def __init__(self):
        self.behaviours: list[tuple] = []
        self.requests: list[dict] = []
        self.lock = threading.Lock()
        server = self

        class Handler(BaseHTTPRequestHandler):
            def log_message(self, *args):
                pass

            def do_POST(self):
                body = json.loads(self.rfile.read(int(self.headers.get("content-length", 0))) or b"{}")
                with server.lock:
                    server.requests.append({"path": self.path, "auth": self.headers.get("authorization"),
                                            "body": body})
                    kind, *args = server.behaviours.pop(0) if server.behaviours else ("status", 599)
                try:
                    if kind == "slow":
                        time.sleep(args[0])
                        kind, args = "ok", args[1:]
                    if kind == "ok":
                        text, p_tok, c_tok = (list(args) + [7, 3])[:3]
                        self._send(200, {
                            "id": "chatcmpl-1", "object": "chat.completion", "created": 0, "model": body["model"],
                            "choices": [{"index": 0, "finish_reason": "stop",
                                         "message": {"role": "assistant", "content": text}}],
                            "usage": {"prompt_tokens": p_tok, "completion_tokens": c_tok,
                                      "total_tokens": p_tok + c_tok}})
                    else:
                        self._send(args[0], {"error": {"message": f"scripted status {args[0]}", "type": "test"}},
                                   {"retry-after": "0"} if args[0] == 429 else {})
                except (BrokenPipeError, ConnectionResetError):
                    pass    # the client gave up waiting: that is the point of the slow case

            def _send(self, code, payload, headers=None):
                data = json.dumps(payload).encode()
                self.send_response(code)
                self.send_header("content-type", "application/json")
                self.send_header("content-length", str(len(data)))
                for k, v in (headers or {}).items():
                    self.send_header(k, v)
                self.end_headers()
                self.wfile.write(data)

        self.httpd = start_server(Handler)

    @property
    def url(self) -> str:
        return base_url(self.httpd)

    def close(self):
        stop_server(self.httpd)


@pytest.fixture
def server(monkeypatch):
    s = ChatServer()
    monkeypatch.delenv("OPENAI_API_KEY", raising=False)     # a local server needs only the base URL
    monkeypatch.setenv("OPENAI_BASE_URL", s.url)
    yield s
    s.close()


def model(spec="openai:local-model?timeout=2&retries=2&backoff=0.01", **kw):
    return create_chat_model(spec, **kw)


def test_a_normal_answer_with_usage_over_http(server):
    server.behaviours = [("ok", "Hello from the server", 42, 5)]
    m = model()
    c = m.complete("goal_state", [Message.system("sys"), Message.user("Say hello.")])
    assert (c.text, c.tokens_in, c.tokens_out, c.model) == ("Hello from the server", 42, 5, "local-model")
    assert c.latency_s > 0
    [req] = server.requests
    assert req["path"] == "/v1/chat/completions" and req["auth"] == f"Bearer {LOCAL_SERVER_KEY}"
    body = req["body"]
    assert body["model"] == "local-model" and body["temperature"] == 0.2 and body["top_p"] == 0.7
    assert body["messages"] == [{"role": "system", "content": "sys"}, {"role": "user", "content": "Say hello."}]
    # a local model has no price: counted, not priced
    assert m.usage_report()["by_stage"]["goal_state"] == {"calls": 1, "tokens_in": 42, "tokens_out": 5,
                                                          "corrections": 0, "cost_usd": 0.0, "unpriced_calls": 1}
    assert m.usage_report()["unpriced_models"] == ["local-model"]


def test_naming_over_http_with_images_and_a_corrective_retry(server):
    server.behaviours = [("ok", "### Objects in each view\n...", 100, 20),
                         ("ok", "There is a red thing and a white thing.", 150, 10),
                         ("ok", "Answer\n---\nobject: red_3D_cuboid, white_3D_cuboid\n---", 200, 12)]
    img = np.full((4, 4, 3), 200, np.uint8)
    names = name_objects(model(), {"top": img, "side": img}, {"top": img, "side": img})
    assert names == ["red_3D_cuboid", "white_3D_cuboid"]
    assert len(server.requests) == 3
    first = server.requests[0]["body"]
    assert first["top_p"] == 0.1                                    # images present
    parts = first["messages"][-1]["content"]
    assert [p["type"] for p in parts] == ["text", "text", "image_url", "text", "image_url"]
    assert parts[2]["image_url"]["url"].startswith("data:image/png;base64,")
    retry = server.requests[2]["body"]["messages"]
    assert retry[-2] == {"role": "assistant", "content": "There is a red thing and a white thing."}
    assert "no object list found" in retry[-1]["content"]


def test_a_slow_answer_past_the_timeout_is_retried(server):
    server.behaviours = [("slow", 1.0, "late"), ("ok", "in time")]
    m = model("openai:local-model?timeout=0.25&retries=2&backoff=0.01")
    assert m.complete("probe", [Message.user("q")]).text == "in time"
    assert len(server.requests) == 2


def test_always_slow_ends_in_a_clear_error(server):
    server.behaviours = [("slow", 0.8, "late"), ("slow", 0.8, "late")]
    m = model("openai:local-model?timeout=0.2&retries=1&backoff=0.01")
    with pytest.raises(ProbeplanError, match=r"stage probe: openai:local-model at .* failed after 2 attempt\(s\): "
                                             r"APITimeoutError"):
        m.complete("probe", [Message.user("q")])


def test_429_then_success(server):
    server.behaviours = [("status", 429), ("ok", "fine now")]
    delays = []
    m = model(sleep=delays.append)
    assert m.complete("predicates", [Message.user("q")]).text == "fine now"
    assert delays == [0.0]          # the server's retry-after: 0 is believed


def test_500s_then_success_with_exponential_backoff(server):
    server.behaviours = [("status", 500), ("status", 503), ("ok", "recovered")]
    delays = []
    m = model("openai:local-model?timeout=2&retries=3&backoff=0.01", sleep=delays.append)
    assert m.complete("actions", [Message.user("q")]).text == "recovered"
    assert delays == [0.01, 0.02] and len(server.requests) == 3


def test_500s_beyond_the_retries_end_in_a_clear_error(server):
    server.behaviours = [("status", 500)] * 3
    with pytest.raises(ProbeplanError, match=r"failed after 3 attempt\(s\): InternalServerError \(HTTP 500\)"):
        model(sleep=lambda s: None).complete("task_plan", [Message.user("q")])
    assert len(server.requests) == 3


def test_a_refusal_is_not_retried(server):
    server.behaviours = [("status", 401), ("ok", "never reached")]
    with pytest.raises(ProbeplanError, match=r"refused the request: AuthenticationError \(HTTP 401\)"):
        model().complete("probe", [Message.user("q")])
    assert len(server.requests) == 1


def test_an_unreachable_server_is_a_clear_error(monkeypatch):
    s = ChatServer()
    url = s.url
    s.close()                       # nothing listens on that port any more
    monkeypatch.setenv("OPENAI_BASE_URL", url)
    monkeypatch.delenv("OPENAI_API_KEY", raising=False)
    with pytest.raises(ProbeplanError, match=r"failed after 2 attempt\(s\): APIConnectionError"):
        model("openai:m?timeout=1&retries=1&backoff=0").complete("probe", [Message.user("q")])


def test_the_planning_path_over_http_recorded_then_replayed(server, tmp_path):
    from pathlib import Path

    from probeplan import dataset
    from probeplan.llm import ScriptWriter

    answers = json.loads((Path(__file__).parent / "fixtures" / "cassettes" / "instance15.json").read_text())
    order = ["predicates", "actions", "actions", "initial_state", "goal_state", "task_plan", "task_plan"]
    queues = {s: list(a) for s, a in answers["responses"].items()}
    server.behaviours = [("ok", queues[s].pop(0), 100 + i, 10) for i, s in enumerate(order)]
    task = dataset.instance_task(15)
    cassette = tmp_path / "run.json"
    live = create_chat_model(f"record:{cassette}=openai:local-model?timeout=5")
    script = ScriptWriter(live, task).write()
    assert len(server.requests) == 7 and 'if __name__ == "__main__":' in script
    recorded = json.loads(cassette.read_text())
    assert [len(recorded["responses"][s]) for s in ("predicates", "actions", "task_plan")] == [1, 2, 2]
    assert recorded["meta"]["backend"] == "openai:local-model"
    replayed = create_chat_model(f"replay:{cassette}")
    assert ScriptWriter(replayed, task).write() == script
    assert replayed.usage_report()["tokens_in"] == live.usage_report()["tokens_in"] == sum(100 + i for i in range(7))


def test_probeplan_run_against_a_local_server_with_only_its_base_url(server, tmp_path, cli):
    """The paper's whole method through `probeplan run`, every model stage answered over HTTP by a local
    OpenAI-compatible server, with no key set: the server replays the instance-15 answers in the order
    a recorded run asked for them."""
    from pathlib import Path

    stages = ["--naming", "llm", "--probing", "robot", "--domain", "llm", "--planner", "llm", "--quiet", "--json"]
    cassette = Path(__file__).parent / "fixtures" / "cassettes" / "instance15.json"
    recording = tmp_path / "recorded.json"
    code, _, err = cli("run", "--instance", "15", *stages, "--llm", f"record:{recording}=replay:{cassette}",
                       "--kb", str(tmp_path / "kb1.sqlite"), "--out", str(tmp_path / "replayed"))
    assert code == 0, err
    exchanges = json.loads(recording.read_text())["exchanges"]
    server.behaviours = [("ok", e["answer"], 40, 4) for e in exchanges]

    code, out, err = cli("run", "--instance", "15", *stages, "--llm", "openai:local-model?timeout=5&retries=1",
                         "--kb", str(tmp_path / "kb2.sqlite"), "--out", str(tmp_path / "live"))
    assert code == 0, err
    d = json.loads(out)
    assert d["validation"]["success"] is True and d["replans"] == 0
    assert d["llm"]["calls"] == len(exchanges) == len(server.requests)
    assert d["llm"]["tokens_in"] == 40 * len(exchanges)
    assert {o["source"] for o in d["objects"]} == {"probed"}
    assert all(r["auth"] == f"Bearer {LOCAL_SERVER_KEY}" for r in server.requests)
