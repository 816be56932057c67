"""The openai backend against hostile servers: drips, huge answers, malformed replies, keys echoed back."""

from __future__ import annotations

import json
import time
from http.server import BaseHTTPRequestHandler

import pytest

from loopback import base_url, start_server, stop_server
from probeplan.llm import Message, create_chat_model
from probeplan.llm.conversation import Conversation, free_text
from probeplan.llm.redact import redact
from probeplan.model import ProbeplanError

KEY = "sk-proj-TESTKEY0123456789abcdefghijklmnop"


def _reply(text: str) -> bytes:
    return json.dumps({"id": "x", "object": "chat.completion", "created": 0, "model": "m",
                       "choices": [{"index": 0, "finish_reason": "stop",
                                    "message": {"role": "assistant", "content": text}}],
                       "usage": {"prompt_tokens": 1, "completion_tokens": 1, "total_tokens": 2}}).encode()


class HostileServer:
    """Answers every POST with ``self.mode``: ok, drip, huge, not_json, no_choices, bad_content, echo_401."""

    def __init__(self):
        self.mode = "ok"
        self.requests: list[dict] = []
        server = self

        class Handler(BaseHTTPRequestHandler):
            def log_message(self, *args):
                pass

            def do_POST(self):
                body = self.rfile.read(int(self.headers.get("content-length", 0)))
                server.requests.append({"size": len(body), "auth": self.headers.get("authorization")})
                try:
                    getattr(self, f"_{server.mode}")()
                except (BrokenPipeError, ConnectionResetError):
                    pass

            def _head(self, code=200, length=None):
                self.send_response(code)
                self.send_header("content-type", "application/json")
                if length is not None:
                    self.send_header("content-length", str(length))
                self.end_headers()

            def _ok(self):
                data = _reply("fine")
                self._head(200, len(data))
                self.wfile.write(data)

            def _drip(self):
                data = _reply("slow")
                self._head(200, len(data))
                for i in range(len(data)):
                    self.wfile.write(data[i:i + 1])
                    self.wfile.flush()
                    time.sleep(0.3)

            def _huge(self):
                data = _reply("x" * 3_000_000)
                self._head(200, len(data))
                self.wfile.write(data)

            def _not_json(self):
                data = b"<html>upstream says hello</html>"
                self._head(200, len(data))
                self.wfile.write(data)

            def _no_choices(self):
                data = b'{"id": "x", "object": "chat.completion", "model": "m"}'
                self._head(200, len(data))
                self.wfile.write(data)

            def _bad_content(self):
                data = json.dumps({"choices": [{"message": {"content": {"nested": 1}}}]}).encode()
                self._head(200, len(data))
                self.wfile.write(data)

            def _echo_401(self):
                data = json.dumps({"error": {"message": f"Incorrect API key provided: {KEY}; also "
                                                        f"Bearer abcdefghijklmnop1234 and sk-other0123456789",
                                             "type": "invalid_request_error"}}).encode()
                self._head(401, len(data))
                self.wfile.write(data)

            def _echo_ok(self):
                data = _reply(f"your key is {KEY}")
                self._head(200, len(data))
                self.wfile.write(data)

        self.httpd = start_server(Handler)

    @property
    def url(self) -> str:
        return base_url(self.httpd)

    def close(self):
        stop_server(self.httpd)


@pytest.fixture
def server(monkeypatch):
    s = HostileServer()
    monkeypatch.setenv("OPENAI_API_KEY", KEY)
    monkeypatch.setenv("OPENAI_BASE_URL", s.url)
    yield s
    s.close()


def ask(spec: str, stage: str = "goal_state"):
    return create_chat_model(spec).complete(stage, [Message.user("hello")])


def test_a_dripping_server_is_cut_off_at_the_call_deadline(server):
    server.mode = "drip"     # one byte every 0.3 s (the whole reply takes a minute): each read is within 5 s
    model = create_chat_model("openai:m?timeout=5&deadline=1.5&retries=3&backoff=0.01")
    start = time.monotonic()
    with pytest.raises(ProbeplanError, match="within the deadline of 1.5 s per call"):
        model.complete("goal_state", [Message.user("hello")])
    assert time.monotonic() - start < 30        # not the minute the reply would take, nor retries of it


def test_the_run_deadline_covers_every_call(server):
    model = create_chat_model("openai:m?deadline=100&run_deadline=1&retries=0")
    assert model.complete("goal_state", [Message.user("q")]).text == "fine"
    server.mode = "drip"
    with pytest.raises(ProbeplanError, match="deadline of 1 s for the whole run"):
        model.complete("goal_state", [Message.user("q")])


def test_an_oversized_answer_fails_the_stage_and_is_never_sent_back(server):
    server.mode = "huge"
    model = create_chat_model("openai:m?max_answer=100000&retries=2")
    with pytest.raises(ProbeplanError, match="larger than .* bytes|more than max_answer"):
        Conversation(model, "goal_state").ask("q", free_text)
    assert len(server.requests) == 1 and server.requests[0]["size"] < 10_000


def test_the_answer_cap_applies_to_the_text(server):
    server.mode = "ok"
    with pytest.raises(ProbeplanError, match="more than max_answer 3"):
        ask("openai:m?max_answer=3")


@pytest.mark.parametrize("mode, why", [("not_json", "not JSON"), ("no_choices", "no choices"),
                                       ("bad_content", "not text")])
def test_malformed_replies_are_the_stages_clean_error(server, cli, mode, why):
    server.mode = mode
    with pytest.raises(ProbeplanError, match=f"stage goal_state: .*malformed reply \\(.*{why}"):
        ask("openai:m?retries=0")


def test_a_key_echoed_in_an_error_is_redacted(server):
    server.mode = "echo_401"
    with pytest.raises(ProbeplanError) as e:
        ask("openai:m?retries=0")
    message = str(e.value)
    assert "401" in message and KEY not in message and "sk-other0123456789" not in message
    assert "abcdefghijklmnop1234" not in message and "[redacted]" in message
    server.mode = "echo_ok"
    assert KEY not in ask("openai:m?retries=0").text


def test_a_url_with_credentials_is_shown_redacted(monkeypatch):
    monkeypatch.setenv("OPENAI_API_KEY", KEY)
    monkeypatch.setenv("OPENAI_BASE_URL", "http://user:hunter2secret@127.0.0.1:9/v1")
    with pytest.raises(ProbeplanError) as e:
        ask("openai:m?retries=0&deadline=3&timeout=1")
    assert "hunter2secret" not in str(e.value) and KEY not in str(e.value)


def test_the_cli_prints_errors_redacted(server, cli, tmp_path):
    server.mode = "echo_401"
    code, out, err = cli("plan", "--instance", "15", "--planner", "llm", "--llm", "openai:m?retries=0")
    assert code == 2 and err.count("\n") == 1 and KEY not in err and "[redacted]" in err


def test_redact_finds_key_looking_strings():
    text = redact("k=sk-abc12345678 Authorization: Bearer tok123456789 api_key='zzzzzzzz' plain words", ["mine1234"])
    assert "sk-abc12345678" not in text and "tok123456789" not in text and "zzzzzzzz" not in text
    assert text.endswith("plain words") and redact("mine1234 here", ["mine1234"]) == "[redacted] here"
