"""A local HTTP server on a free loopback port, for the tests that speak a protocol to an endpoint."""

from __future__ import annotations

import threading
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer


def start_server(handler: type[BaseHTTPRequestHandler]) -> ThreadingHTTPServer:
    """Serve ``handler`` on 127.0.0.1 in a daemon thread; a hung request never holds the test up at close."""
    httpd = ThreadingHTTPServer(("127.0.0.1", 0), handler)
    httpd.daemon_threads = True
    httpd.block_on_close = False
    threading.Thread(target=httpd.serve_forever, kwargs={"poll_interval": 0.05}, daemon=True).start()
    return httpd


def base_url(httpd: ThreadingHTTPServer) -> str:
    """The OpenAI-compatible base URL of the server."""
    return f"http://127.0.0.1:{httpd.server_address[1]}/v1"


def stop_server(httpd: ThreadingHTTPServer) -> None:
    httpd.shutdown()
    httpd.server_close()
