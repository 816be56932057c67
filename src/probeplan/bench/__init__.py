"""The paper's evaluation (Sec. 5): sweeps of trials, scored beside the published numbers.

- :mod:`.trial`, :mod:`.store` — a trial and its record; the fsync'd JSONL store that makes sweeps resumable
- :mod:`.executors` — where trials run: ``local`` (process pool) or ``ray``, by name
- :mod:`.benchmark` — the :class:`~.benchmark.Benchmark` interface, :class:`~.benchmark.SweepOptions`, the registry
- :mod:`.planning`, :mod:`.detection`, :mod:`.naming`, :mod:`.probing` — the four benchmarks (Fig. 9a, Table 1a–c, Fig. 8)
- :mod:`.stages` — the one place that calls the other stages (lab, perception, planners, probers, language models)
- :mod:`.harness` — :func:`~.harness.run_sweep`, what every ``probeplan bench`` sweep command calls
- :mod:`.report`, :mod:`.plots`, :mod:`.outputs` — tables, figures, CSV/JSON and the Markdown report
- ``paper_results.yaml`` — the paper's published numbers, as data
"""
