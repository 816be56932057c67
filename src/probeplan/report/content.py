"""What a run's report says, built from the run JSON and the files the run wrote.

The order follows the pipeline, so a reader new to the method can follow it:
the scene as the cameras saw it, the objects' properties and where each came
from, every probe with its three images and measurements, the domain and
instance the planner worked on, the plan, the validator's verdict, and what
the run cost in time and language-model calls.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from ..instance.describe import INIT_HEADER
from ..model import CONSTRAINTS, PROPERTY_MEANINGS, KbStatus, ObjectName, Property, Source
from ..result import ObjectOutcome, RunResult
from .blocks import Block, Bullets, Code, Columns, Details, Figure, Figures, Heading, Nav, Para, Table

_STAGE_WORDS = {
    "naming": {"offline": "measured colour, dimension and shape (offline)", "llm": "language model"},
    "probing": {"measured": "decision tree over measured deformation (offline)", "image": "language model, before image",
                "image+name": "language model, before image and a label", "robot": "language model, robot's three images",
                "robot+tree": "language model, following the decision tree"},
    "domain": {"offline": "compiled from the properties and constraints (offline)", "llm": "written by the language model"},
    "planner": {"llm": "the language model writes the plan as Python", "fast-downward": "Fast Downward, classical planner",
                "fast-downward-opt": "Fast Downward, optimal search"},
}
_UNITS = {"_n": " (N)", "_m": " (m)", "_s": " (s)", "_m2": " (m²)"}
_SECTIONS = [("scene", "1. Scene"), ("properties", "2. Properties"), ("probes", "3. Probes"),
             ("domain", "4. Domain and instance"), ("plan", "5. Plan"), ("validation", "6. Validation"),
             ("costs", "7. Time and model use"), ("transcript", "8. Transcript")]
_PHASE_WORDS = {"before": "before the action", "during": "during the action", "after": "after the robot let go"}
_ACTION_WORDS = {"bend": "bent it", "fold": "folded it", "push": "pushed down on it"}
_TIMING_WORDS = {
    "setup": "laying out the scene", "capture": "capturing the views", "detect": "detecting the objects",
    "name": "naming", "kb": "knowledge base look-ups and writes", "probe": "robot actions (probing)",
    "decide": "deciding properties from the probes", "save": "saving probe images and sensing",
    "domain": "domain", "instance": "instance (initial state and goal)", "plan": "planning",
    "validate": "validating in the sandbox", "execute": "executing the plan in the lab",
    "report": "writing the report", "total": "total",
}


def _fmt(v: Any) -> str:
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, float):
        return f"{v:.4g}"
    if v is None:
        return "—"
    if isinstance(v, list):
        return ", ".join(_fmt(x) for x in v) if len(v) <= 8 else f"{len(v)} values"
    return str(v)


def _flatten(d: dict, prefix: str = "") -> list[tuple[str, Any]]:
    rows: list[tuple[str, Any]] = []
    for k, v in d.items():
        key = f"{prefix}{k}"
        if isinstance(v, dict):
            rows += _flatten(v, key + ".")
        else:
            rows.append((key, v))
    return rows


def _label(key: str) -> str:
    """``peak_force_n`` → ``peak force (N)``."""
    for suffix, unit in sorted(_UNITS.items(), key=lambda kv: -len(kv[0])):
        if key.endswith(suffix):
            return key[: -len(suffix)].replace("_", " ") + unit
    return key.replace("_", " ")


def _rel(path: str, run: RunResult) -> str:
    p, out = Path(path), Path(run.out)
    try:
        return str(p.relative_to(out))
    except ValueError:
        return str(p)


def _words(props: list[str]) -> str:
    return ", ".join(Property(p).word for p in props) if props else "—"


# ---------------------------------------------------------------------------------------------- sections

def _summary(run: RunResult) -> list[Block]:
    scene = run.scene
    n = len(run.objects)
    title = f"probeplan run: {scene.source} (seed {scene.seed})"
    val = run.validation
    if run.success:
        rounds = ("with no replanning" if run.replans == 0 else
                  f"after {run.replans} replanning round{'s' if run.replans != 1 else ''}")
        verdict = (f"The plan was found and validated: {run.plan_length} steps "
                   f"(the shortest possible is {run.optimal_length}), {rounds}.")
        tone = "ok"
    else:
        why = val.semantic_errors[:1] or [val.syntax_error or val.runtime_error or val.blocked
                                            or "the goal was not reached"]
        verdict = (f"No valid plan after {run.replans} replanning round{'s' if run.replans != 1 else ''}: "
                   f"{why[0]}")
        tone = "bad"
    blocks: list[Block] = [
        Heading(1, title),
        Para(verdict, tone),
        *([Para(f"Could not be probed, so their property is unknown: {', '.join(run.unknown)}. The plan treats "
                "them as plastic (never bent, folded or pushed; placed once a compressible object is in the bin), "
                "and they were not added to the knowledge base.", "bad")] if run.unknown else []),
        Para(f"{n} object{'s' if n != 1 else ''} on the table: {run.probed} probed by the robot in this run, "
             f"{run.known} already in the knowledge base. Instruction: “{scene.instruction}” "
             f"Total time {run.timings.get('total', 0):.1f} s; {run.llm_calls} language-model call"
             f"{'s' if run.llm_calls != 1 else ''}."),
        *_kb_summary(run),
        Para("How this run worked: two cameras looked at the table; every object was found and named "
             "color_dimension_shape; objects already in the knowledge base K kept their known property, and each "
             "unseen one was handed to the robot, which bent, folded or pushed it (by its dimension) and watched "
             "whether it changed shape and recovered. With the properties known, the planning domain and the "
             "problem were generated, a plan was made, and the plan was run as a Python script in a sandbox "
             "that checks every rule.", "note"),
    ]
    st = run.stages
    rows = [["naming", st.naming, _STAGE_WORDS["naming"].get(st.naming, "")],
            ["probing", st.probing, _STAGE_WORDS["probing"].get(st.probing, "")],
            ["domain", st.domain, _STAGE_WORDS["domain"].get(st.domain, "")],
            ["planner", st.planner, _STAGE_WORDS["planner"].get(st.planner, run.planner)],
            ["language model", st.llm, "none called: every stage ran offline" if st.llm == "offline"
             else "one model for every model stage"],
            ["knowledge base", run.kb, "where learned properties are kept, with their evidence, for later runs"]]
    ex = run.execution
    if ex and "steps" in ex:
        blocks.append(Para(f"Executed in the lab: {ex['in_bin']} of {ex['objects_total']} objects in the bin, "
                           f"{ex['damaged']} damaged — " + ("the bin was packed." if ex["success"] else
                                                            "the execution did not succeed."),
                           "ok" if ex["success"] else "bad"))
    nav = _SECTIONS + ([("execution", "Execution in the lab")] if ex else [])
    blocks += [Nav(nav), Table(["stage", "choice", "what it means"], rows)]
    if run.warnings:
        blocks += [Heading(3, "Warnings"), Bullets(run.warnings)]
    return blocks


_KB_POLICY_WORDS = {
    "trust": "a name found in K was used as stored, as in the paper's Alg. 1 (doubts are warned about, not checked)",
    "confirm": "a name found in K was checked by the robot before it was used",
    "probe": "K was not used for deciding; every object was probed and K only filled",
}


def _kb_summary(run: RunResult) -> list[Block]:
    counts = run.kb_counts
    if not counts:
        return []
    checks = run.kb_checks or {}
    policy = run.kb_policy
    text = (f"Knowledge base policy `{policy}`: {_KB_POLICY_WORDS.get(policy, '')}. {counts['trusted']} trusted, "
            f"{counts['confirmed']} confirmed by a check, {counts['contradicted']} contradicted (a look-alike found "
            f"and decided afresh), {counts['probed']} probed.")
    if checks.get("checks"):
        text += (f" The {checks['checks']} check(s) cost {checks['probes']} probe(s) and {checks['seconds']:.2f} s "
                 "of acting and deciding.")
    return [Para(text, "bad" if counts["contradicted"] else "")]


def _checks(run: RunResult) -> list[Block]:
    """Each check of a knowledge-base hit, with what it compared and the images it took."""
    checked = [o for o in run.objects if o.kb.get("check")]
    if not checked:
        return []
    blocks: list[Block] = [
        Heading(3, "Checks against the knowledge base"),
        Para("Under the confirm policy the robot acted on every object whose name K knew before using K's answer. "
             "A check that agrees uses the entry; one that disagrees has found a look-alike, whose property the "
             "check itself decides, and which is stored as a variant of the name.")]
    for o in checked:
        kb, c = o.kb, o.kb["check"]
        verdict = "agreed" if c.get("agreed") else "disagreed: look-alike"
        sim = c.get("fingerprint_similarity")
        line = (f"checked against {ObjectName.parse(o.name).base}#{c.get('checked_variant')} ({_words(c.get('stored_properties') or [])}) with a {c.get('action')}: "
                f"measured {_words([c.get('measured_property')])}, {verdict}; {c.get('probes')} probe(s), "
                f"{c.get('seconds', 0):.2f} s" + (f"; fingerprint similarity {sim:.2f}" if sim is not None else ""))
        blocks += [Heading(4, f"{o.name}: {verdict}"), Para(line, "ok" if c.get("agreed") else "bad")]
        if c.get("summary"):
            blocks.append(Para(f"In short: {c['summary']}"))
        images = c.get("images") or {}
        if images:
            blocks += [_probe_figures(images, "side"),
                       Details("the same check from the top camera", [_probe_figures(images, "top")])]
        for w in kb.get("warnings") or []:
            blocks.append(Para(w, "bad"))
    return blocks


def _scene(run: RunResult) -> list[Block]:
    f = run.files
    blocks: list[Block] = [
        Heading(2, "1. The scene", "scene"),
        Para("What the top and side cameras saw, with each detected object boxed and labelled with its name. "
             "The white lines join each box to its three nearest neighbours; that graph is what lets a reader "
             "(or a language model) tell which object is which in the other view."),
        Figures([Figure(f["annotated_top"], "top view, annotated"), Figure(f["annotated_side"], "side view, annotated")]),
        Details("the raw views and the empty table", [
            Figures([Figure(f["top"], "top view"), Figure(f["side"], "side view")]),
            Figures([Figure(f["background_top"], "empty table, top"),
                     Figure(f["background_side"], "empty table, side")])]),
    ]
    rows = []
    for d in run.detections:
        rows.append([str(d["index"]), d["name"], d["dimension"], d["shape"], d["color"],
                     f"({d['position'][0]:+.3f}, {d['position'][1]:+.3f})",
                     f"{d['extent'][0] * 100:.1f} × {d['extent'][1] * 100:.1f}", f"{d['height'] * 100:.1f}"])
    blocks += [Para("What perception measured (metres on the table; footprint and height in centimetres):"),
               Table(["#", "perception's name", "dim.", "shape", "colour", "position x, y (m)", "footprint (cm)",
                      "height (cm)"], rows)]
    naming = run.naming or {}
    if naming.get("matched"):
        blocks += [Para(f"The language model named the objects from the {naming.get('variant', '')} views; each of "
                        "its names was tied to the detection whose measured colour, dimension and shape agree best:"),
                   Table(["model's name", "detection #", "perception's name"],
                         [[m["name"], str(m["detection"]), m["perception_name"]] for m in naming["matched"]])]
    return blocks


def _source_words(o: ObjectOutcome) -> str:
    status, kb = o.kb_status, o.kb
    variant = f"#{kb['variant']}" if kb.get("variant") else ""
    if status == "contradicted":
        return f"look-alike of K's {variant}: decided afresh by the check, stored as #{kb.get('stored_as')}"
    if status == "confirmed":
        return f"knowledge base {variant} ({o.provenance}), confirmed by a check"
    if status == "trusted":
        return (f"knowledge base {variant} ({o.provenance}), trusted"
                + (" — possible look-alike" if kb.get("lookalike_warning") else ""))
    if o.source is Source.PROBED:
        return "probed in this run"
    if o.source is Source.UNKNOWN:
        return "unknown: could not be probed (planned with the conservative assumption; not stored)"
    return f"knowledge base ({o.provenance})"


def _evidence_line(o: ObjectOutcome) -> str:
    ev = o.evidence
    method = ev.get("method", "")
    if o.source is Source.KB:
        return f"stored earlier{', decided by ' + method if method else ''}"
    if o.source is Source.UNKNOWN:
        failed = ev.get("failed_attempts") or [{}]
        return (f"{ev.get('action', '')} failed {ev.get('attempts', len(failed))} time(s); last: "
                f"{failed[-1].get('error', '')}")
    bits = [f"{ev.get('action', '')}, decided by {method}"]
    summary = ev.get("sensing_summary") or {}
    if "peak_force_n" in summary:
        bits.append(f"peak force {summary['peak_force_n']:.3g} N")
    return "; ".join(bits)


def _properties(run: RunResult) -> list[Block]:
    rows, tones = [], []
    for o in run.objects:
        rows.append([o.name, _words(o.properties), _source_words(o), _evidence_line(o)])
        tones.append("bad" if o.source is Source.UNKNOWN else o.source.value)
    meanings = [f"`{p.value}`: {PROPERTY_MEANINGS[p]}" for p in Property]
    return [Heading(2, "2. Physical properties", "properties"),
            Para("Each object's property and where it came from. A probed object was acted on by the robot in this "
                 "run and has been added to the knowledge base, so the next run will not touch it."),
            Table(["object", "property", "source", "evidence"], rows, tones),
            Details("what the five properties mean", [Bullets(meanings)])]


_BRANCH_COLUMNS = (("node", "question"), ("measure", "measure"), ("value", "measured"), ("threshold", "threshold"),
                   ("answer", "answer"))


def _decision_path(branch: list) -> Table | None:
    """The decision tree's path, node by node, when the prober recorded one."""
    if not branch or not all(isinstance(b, dict) for b in branch):
        return None
    cols = [(k, label) for k, label in _BRANCH_COLUMNS if any(k in b for b in branch)]
    cols += [(k, k.replace("_", " ")) for k in sorted({k for b in branch for k in b}) if k not in dict(cols)]
    return Table([label for _, label in cols], [[_fmt(b.get(k)) for k, _ in cols] for b in branch])


def _second_look(rule: dict, why: str, column: str, probe_words) -> list[Block]:
    """A rule that probed an object again (the re-probe rule, the flap check): why, each probe's decision with
    ``column`` filled by ``probe_words``, and the images of the probes it did not keep."""
    kept = rule.get("chosen", 0)
    probes = rule["probes"]
    blocks: list[Block] = [
        Para(why),
        Table(["probe", column, "decided", "margin", "path", ""],
              [[str(k + 1), probe_words(q), q.get("property", "failed"), _fmt(q.get("margin")),
                q.get("summary") or q.get("error", ""), "kept" if k == kept else ""] for k, q in enumerate(probes)])]
    for k, q in enumerate(probes):
        if k != kept and q.get("images"):
            blocks.append(Details(f"probe {k + 1} ({column} {probe_words(q)}), not kept",
                                  [_probe_figures(q["images"], "side")]))
    return blocks


def _evidence_blocks(ev: dict) -> list[Block]:
    prober = dict(ev.get("prober") or {})
    reasoning = prober.pop("reasoning", None)
    answers = prober.pop("answers", None)
    summary_text = prober.pop("summary", None)
    principal = prober.pop("principal_measure", None)
    path = _decision_path(prober.pop("branch", None) or [])
    measurements = prober.pop("measurements", None)
    reprobe = prober.pop("reprobe", None)
    flap_check = prober.pop("flap_check", None)
    blocks: list[Block] = []
    if isinstance(reprobe, dict) and reprobe.get("probes"):
        blocks += _second_look(
            reprobe, f"The first probe's decision was close to a threshold ({reprobe.get('why', '')}), so the robot "
                     "probed the object again with a larger deformation; the clearer of the two decided.",
            "strength", lambda q: _fmt(q.get("strength")))
    if isinstance(flap_check, dict) and flap_check.get("probes"):
        blocks += _second_look(
            flap_check, f"{str(flap_check.get('why', '')).capitalize()}. A flap that stays up shows a crease the sheet "
                        "kept, and decides plastic if it does so clearly.",
            "fold", lambda q: f"a {_fmt(q['flap_m'])} m flap" if q.get("flap_m") else "in half")
    elif isinstance(flap_check, dict) and flap_check.get("probe"):
        blocks.append(Para(f"The flap check could not fold a flap: {flap_check['probe'].get('error', '')}"))
    if path is not None:
        blocks += [Para("The decision tree's path through this probe:"), path]
    if summary_text and path is None:
        blocks.append(Para(f"In short: {summary_text}"))
    if principal:
        blocks.append(Para(f"Measure of shape used: {principal}."))

    flat = _flatten(prober)
    rows = [[_label(k), _fmt(v)] for k, v in flat if not (isinstance(v, str) and len(v) > 160)]
    long_text = [(k, v) for k, v in flat if isinstance(v, str) and len(v) > 160]
    columns: list[list[Block]] = []
    if rows:
        what = "recorded" if reasoning or answers else "used"
        columns.append([Para(f"What the prober {what}:"), Table(["", "value"], rows)])
    sensing = ev.get("sensing_summary") or {}
    if sensing:
        columns.append([Para("What the robot felt (end-effector travel and contact force):"),
                        Table(["", "value"], [[_label(k), _fmt(v)] for k, v in sensing.items()])])
    if columns:
        blocks.append(Columns(columns))
    if isinstance(measurements, dict) and measurements:
        blocks.append(Details(f"all {len(measurements)} measurements of this probe",
                              [Table(["measurement", "value"], [[_label(k), _fmt(v)] for k, v in _flatten(measurements)])]))
    for k, v in long_text:
        blocks += [Para(f"{_label(k)}:"), Code(v, wrap=True)]
    if reasoning:
        blocks += [Para("The model's reasoning:"), Code(str(reasoning), wrap=True)]
    if answers:
        blocks += [Details(f"the model's {len(answers)} raw answer(s)", [Code(str(a), wrap=True) for a in answers])]
    return blocks


def _media_blocks(media: dict) -> list[Block]:
    """A probe's recording, its zoomed difference view (pushes) and its force and travel plot, where present."""
    blocks: list[Block] = []
    animations = [Figure(media[f"animation_{v}"], f"the probe as it happened ({v} camera)")
                  for v in ("side", "top") if media.get(f"animation_{v}")]
    if animations:
        blocks.append(Figures(animations))
    if media.get("difference"):
        blocks.append(Figures([Figure(media["difference"], "side camera, zoomed on the object: before, during, "
                                                           "after, and where during and after differ from before")]))
    if media.get("sensing_plot"):
        blocks.append(Figures([Figure(media["sensing_plot"], "what the robot felt: force and travel of the acting "
                                                             "end effector over time")]))
    return blocks


def _probe_figures(images: dict, view: str) -> Figures:
    return Figures([Figure(images.get(ph, {}).get(view, ""), f"{_PHASE_WORDS[ph]} ({view})")
                    for ph in ("before", "during", "after")])


def _probes(run: RunResult) -> list[Block]:
    blocks: list[Block] = [Heading(2, "3. Probes", "probes")]
    probed = [o for o in run.objects if o.source is Source.PROBED and o.kb_status is not KbStatus.CONTRADICTED]
    known = [o for o in run.objects if o.source is Source.KB]
    unknown = [o for o in run.objects if o.source is Source.UNKNOWN]
    if not probed and not unknown:
        blocks.append(Para("Nothing was probed: every object was already in the knowledge base."))
    for o in probed:
        ev = o.evidence
        action = ev.get("action", "")
        images = ev.get("images") or {}
        blocks += [Heading(3, f"{o.name}: {action} → {_words(o.properties)}"),
                   Para(f"The robot {_ACTION_WORDS.get(action, action)}, then undid the action and let go. The three "
                        f"images are the scene before the action, during it, and after recovery; the property was "
                        f"decided by `{ev.get('method', '')}`."),
                   _probe_figures(images, "side"),
                   Details("the same probe from the top camera", [_probe_figures(images, "top")])]
        blocks += _media_blocks(ev.get("media") or {})
        blocks += _evidence_blocks(ev)
        if ev.get("sensing"):
            blocks.append(Para(f"The robot's sensing over time (CSV, one row per sample): `{_rel(ev['sensing'], run)}`"))
    for o in unknown:
        ev = o.evidence
        blocks += [Heading(3, f"{o.name}: {ev.get('action', '')} failed → unknown"),
                   Para(f"Every attempt to probe it failed, so its property is unknown. The plan treats it as "
                        f"{_words([ev.get('assumed', 'is_plastic')])} (never bent, folded or pushed; placed only once a "
                        "compressible object is in the bin), and it was not added to the knowledge base.", "bad"),
                   Table(["attempt", "stage", "error"],
                         [[str(f.get("attempt", "")), f.get("stage", ""), f.get("error", "")]
                          for f in ev.get("failed_attempts") or []])]
    blocks += _checks(run)
    if known:
        blocks += [Heading(3, "Known objects"),
                   Para("These came from the knowledge base with no action. When an earlier run probed them, its "
                        "images are shown if they are still on disk.")]
        for o in known:
            ev = o.evidence
            images = ev.get("images") or {}
            inner: list[Block] = []
            if images:
                inner.append(_probe_figures(images, "side"))
            inner += _evidence_blocks(ev)
            line = f"`{o.name}`: {_words(o.properties)} ({o.provenance}"
            line += f", {ev.get('method')}" if ev.get("method") else ""
            blocks.append(Details(line + ")", inner or [Para("no evidence stored")]))
    return blocks


def _read(path: str | None) -> str:
    return Path(path).read_text() if path and Path(path).is_file() else ""


def _pipe_table(text: str) -> Table | None:
    lines = [l.strip() for l in text.splitlines() if l.strip().startswith("|")]
    rows = [[c.strip() for c in l.strip("|").split("|")] for l in lines]
    rows = [r for r in rows if not all(set(c) <= set("-: ") for c in r)]
    return Table(rows[0], rows[1:]) if rows else None


def _domain(run: RunResult) -> list[Block]:
    f = run.files
    kept = set(run.constraints)
    blocks: list[Block] = [Heading(2, "4. Domain and instance", "domain")]
    blocks += [Para("The rules the plan must obey (the constraint set C), as compiled for these objects:"),
               Bullets([f"({c.number}) {c.text}" + ("" if c.number in kept else " (dropped: it does not apply here)")
                        for c in CONSTRAINTS])]
    who = "the language model" if run.stages.domain == "llm" else "the offline domain generator"
    blocks += [Para(f"The domain as executable Python (`Object`, `Box` and `Action` with one method per primitive), "
                    f"written by {who}:"),
               Details("domain.py", [Code(_read(f.get("domain_python")), "python")])]
    if f.get("domain_pddl"):
        blocks += [Details("the same domain and problem as PDDL", [Code(_read(f.get("domain_pddl")), "lisp"),
                                                                   Code(_read(f.get("problem_pddl")), "lisp")])]
    goal = _read(f.get("goal"))
    table = _pipe_table(goal)
    blocks += [Para("The goal the plan must reach (– means: not required):")]
    blocks += [table] if table else [Code(goal)]
    script = _read(f.get("script"))
    init = script.split(INIT_HEADER, 1)[1].split('if __name__', 1)[0] if INIT_HEADER in script else ""
    if init.strip():
        blocks += [Details("the initial state (every object outside the bin)",
                           [Code(INIT_HEADER + "\n" + init.strip(), "python")])]
    return blocks


def _plan(run: RunResult) -> list[Block]:
    blocks: list[Block] = [Heading(2, "5. Plan", "plan")]
    if run.plan:
        rows = []
        for k, step in enumerate(run.plan, 1):
            action, _, args = str(step).partition(" ")
            rows.append([str(k), f"`{action}`", f"`{args}`" if args else ""])
        blocks += [Para(f"{run.plan_length} steps by {run.planner}, in order:"),
                   Table(["step", "action", "object"], rows)]
    else:
        blocks.append(Para("The planner returned no plan.", "bad"))
    if len(run.rounds) > 1:
        rows = []
        for r in run.rounds:
            problem = ("ok" if r["success"] else
                       (r["semantic_errors"][0] if r["semantic_errors"] else r["syntax_error"] or r["runtime_error"]
                        or r["blocked"] or "goal not reached"))
            outcome = {None: "valid", "I": "case I: a rule broken", "II": "case II: goal not reached"}.get(
                r["case"], f"script failed ({r['case']})")
            rows.append([str(r["round"]), outcome, str(r["plan_length"]), problem])
        blocks += [Para("Replanning: each round's script was run by the validator; its output went back to the planner, "
                        "which revised its actions and then the plan (case I: a rule was broken; case II: no rule was "
                        "broken but the goal was not reached)."),
                   Table(["round", "outcome", "steps", "first problem"], rows,
                         ["ok" if r["success"] else "bad" for r in run.rounds])]
        scripts = [Details(f"round {r['round']} script", [Code(_read(run.files.get(f"round_{r['round']}")), "python")])
                   for r in run.rounds]
        blocks += scripts
    blocks += [Details("the complete script that was validated (plan.py)", [Code(_read(run.files.get("script")), "python")])]
    return blocks


def _validation(run: RunResult) -> list[Block]:
    v = run.validation
    blocks: list[Block] = [Heading(2, "6. Validation", "validation"),
                           Para("The script was executed in a sandbox, where every action checks its preconditions "
                                "and prints a `Cannot …` line when a rule is broken. Outside the sandbox, the steps it "
                                "printed were then replayed on the task's own domain from the true initial state, and "
                                "the resulting state was compared with the goal.")]
    if v.success:
        blocks.append(Para("Valid: no rule was broken and the goal was reached.", "ok"))
    else:
        problems = v.semantic_errors + [f"not allowed: {x}" for x in v.violations]
        problems += [x for x in (v.syntax_error, v.runtime_error, v.blocked) if x]
        if not v.goal_reached:
            problems.append("goal not reached" + (f": {', '.join(v.unreached)}" if v.unreached else ""))
        blocks += [Para("Not valid.", "bad"), Bullets(problems or ["the script did not succeed"])]
    blocks += [Details(f"the script's output ({len(v.output)} lines)", [Code("\n".join(v.output) or "(no output)")])]
    return blocks


def _execution(run: RunResult) -> list[Block]:
    """The plan carried out in the lab: the film, the packed bin, every step and every object's outcome."""
    ex = run.execution
    if not ex:
        return []
    blocks: list[Block] = [Heading(2, "Execution in the lab", "execution")]
    if "steps" not in ex:
        return blocks + [Para(ex.get("skipped", "The plan was not executed."), "note")]
    inner = ex["bin_inner_m"]
    blocks.append(Para(
        f"The robot carried the plan out on the objects with their true materials, in a bin of "
        f"{inner[0] * 100:.1f} × {inner[1] * 100:.1f} cm, {inner[2] * 100:.1f} cm deep. "
        + ("Every object ended in the bin and none was damaged." if ex["success"] else
           f"{ex['left_out']} object(s) not in the bin, {ex['damaged']} damaged.")
        + f" Fill height {ex['fill_height_m'] * 100:.1f} cm; {ex['retries']} step(s) retried.",
        "ok" if ex["success"] else "bad"))
    files = ex.get("files", {})
    figs = [Figure(files[k], c) for k, c in (("video", "the whole execution, side camera"),
                                             ("bin_top", "the packed bin from above"),
                                             ("bin_side", "the packed bin from the side")) if k in files]
    if figs:
        blocks.append(Figures(figs))
    rows = [[str(s["index"]), f"`{s['step']}`", str(s["attempts"]), _fmt(s["grasp_held"]), s["seen"] or "—",
             s["note"]] for s in ex["steps"]]
    blocks += [Para("Every step as the cameras saw it afterwards (a step whose result was not what the plan expects "
                    "was tried again):"),
               Table(["#", "step", "attempts", "grasp held", "seen", "what happened"], rows,
                     ["" if s["ok"] else "bad" for s in ex["steps"]])]
    rows = [[o["name"], _fmt(o["in_bin"]), _fmt(o["damaged"]), f"{o['permanent_deformation']:.3g}",
             f"{o['top_height_m'] * 100:.1f}", o["reason"] or "—"] for o in ex["objects"]]
    blocks += [Para("Each object after everything settled, measured in the simulation:"),
               Table(["object", "in the bin", "damaged", "permanent deformation", "top above floor (cm)", "why"], rows,
                     ["ok" if o["in_bin"] and not o["damaged"] else "bad" for o in ex["objects"]])]
    return blocks


def _costs(run: RunResult) -> list[Block]:
    t = run.timings
    total = t.get("total") or sum(t.values()) or 1.0
    order = [k for k in _TIMING_WORDS if k in t] + [k for k in t if k not in _TIMING_WORDS]
    rows = [[_TIMING_WORDS.get(k, k), f"{t[k]:.2f}", f"{100 * t[k] / total:.0f} %" if k != "total" else ""]
            for k in order]
    blocks: list[Block] = [Heading(2, "7. Time and language-model use", "costs"),
                           Table(["stage", "seconds", "share"], rows)]
    llm = run.llm
    if llm.get("calls"):
        rows = [[stage, str(u["calls"]), str(u["tokens_in"]), str(u["tokens_out"]), str(u.get("corrections", 0)),
                 _usd(u.get("cost_usd", 0.0))] for stage, u in llm["by_stage"].items()]
        rows.append(["all stages", str(llm["calls"]), str(llm["tokens_in"]), str(llm["tokens_out"]),
                     str(llm.get("corrections", 0)), _usd(llm.get("cost_usd", 0.0))])
        prices = llm.get("prices", {})
        unpriced = (f" No price is known for {', '.join(llm['unpriced_models'])}: those calls are not in the cost."
                    if llm.get("unpriced_models") else "")
        blocks += [Para(f"Language model `{llm.get('backend', '')}`: calls, tokens and cost per stage (corrections: "
                        "answers that could not be used and were asked again; a replayed cassette reports the tokens "
                        "it recorded, 0 when it has none)."),
                   Table(["stage", "calls", "tokens in", "tokens out", "corrections", "cost (USD)"], rows),
                   Para(f"Cost of the run: {_usd(llm.get('cost_usd', 0.0))} US dollars, the sum over the "
                        f"{llm['calls']} calls of the transcript, at the prices of {prices.get('source', 'the price table')} "
                        f"(per {int(prices.get('per_tokens', 1e6)):,} tokens; override with $PROBEPLAN_PRICES)."
                        + unpriced)]
    else:
        blocks.append(Para("No language model was used."))
    files = run.files
    blocks += [Heading(3, "Files"),
               Para(f"In `{run.out}`; each probed object's images, recording, plot and sensing are under "
                    "`probes/<name>/`. The links open the files beside this report."),
               Table(["file", "path"], [[k.replace("_", " "), f"[{_rel(v, run)}]({_rel(v, run)})"]
                                        for k, v in files.items() if not k.startswith("round_")])]
    return blocks


def _usd(v: float | None) -> str:
    return "—" if v is None else f"{v:.6f}"


def _transcript(run: RunResult) -> list[Block]:
    """Every model call, grouped by stage, each stage collapsed: the newest message of each call and the answer."""
    from ..llm.transcript import read_transcript

    path = run.files.get("llm_transcript")
    if not path or not Path(path).is_file():
        return []
    entries = read_transcript(Path(path))
    blocks: list[Block] = [Heading(2, "8. Language-model transcript", "transcript"),
                           Para(f"Every call of the run, in `{_rel(path, run)}` (one JSON object per line: stage, the "
                                "messages sent with images as files, the answer, tokens, latency, cost). Below, per "
                                "stage, each call's newest message and its answer; the earlier turns of a conversation "
                                "are in the file.")]
    stages: dict[str, list[dict]] = {}
    for e in entries:
        stages.setdefault(e["stage"], []).append(e)
    for stage, calls in stages.items():
        cost = sum(c.get("cost_usd") or 0.0 for c in calls)
        inner: list[Block] = []
        for c in calls:
            last = c["messages"][-1] if c["messages"] else {"parts": []}
            prompt = "\n".join(p["text"] if "text" in p else f"[image {p['image']}]" for p in last["parts"])
            head = (f"Call {c['call']} ({stage} #{c['n']}), model {c.get('model') or '?'}: {c['tokens_in']} tokens in, "
                    f"{c['tokens_out']} out, {_usd(c.get('cost_usd'))} USD"
                    + (f", {c['latency_s']:.2f} s" if c.get("latency_s") else ""))
            inner += [Para(head), Code(prompt, wrap=True)]
            inner += [Para("Answer:"), Code(c["answer"], wrap=True)] if c.get("answer") is not None else \
                [Para(f"No answer: {c.get('error')}", "bad")]
        blocks.append(Details(f"{stage}: {len(calls)} call{'s' if len(calls) != 1 else ''}, "
                              f"{sum(c['tokens_in'] for c in calls)} tokens in, "
                              f"{sum(c['tokens_out'] for c in calls)} out, {_usd(cost)} USD", inner))
    return blocks


def _failure(run: RunResult) -> list[Block]:
    """The report of a run that stopped at a stage: where, why, and what had been done and spent."""
    scene = run.scene
    stage = run.failed_stage
    error = (run.error or "").removeprefix(f"stage {stage}: ")
    blocks: list[Block] = [
        Heading(1, f"probeplan run failed: {scene.source} (seed {scene.seed})"),
        Para(f"The run stopped at stage {stage}: {error}", "bad"),
        Para(f"{len(run.objects)} object(s) had their properties settled before it stopped; "
             f"{run.llm_calls} language-model call(s) were made, costing {_usd(run.llm.get('cost_usd', 0.0))} "
             "US dollars. The run JSON, the transcript and this report were written all the same."),
    ]
    if run.warnings:
        blocks += [Heading(3, "Warnings"), Bullets(run.warnings)]
    if run.objects:
        blocks += [Table(["object", "property", "source"],
                         [[o.name, _words(o.properties), o.source.value] for o in run.objects])]
    return blocks + _costs(run)


def build(run: RunResult) -> tuple[str, list[Block]]:
    """The report's title and blocks for one run (a failed run gets a short report of what was done)."""
    if run.status == "failed":
        blocks = _failure(run) + _transcript(run)
        return (blocks[0].text if isinstance(blocks[0], Heading) else "probeplan run"), blocks
    blocks = _summary(run) + _scene(run) + _properties(run) + _probes(run) + _domain(run) + _plan(run) \
        + _validation(run) + _execution(run) + _costs(run) + _transcript(run)
    title = blocks[0].text if isinstance(blocks[0], Heading) else "probeplan run"
    return title, blocks
