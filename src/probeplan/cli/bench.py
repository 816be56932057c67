"""Commands: ``probeplan bench …``, the benchmarks. Each stage adds its own benchmark commands to :data:`bench_app`."""

import typer

from . import app

bench_app = typer.Typer(help="Benchmarks: speed, memory and the paper's evaluation.", no_args_is_help=True)
app.add_typer(bench_app, name="bench")
