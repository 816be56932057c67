"""Reading real-looking answers: object lists, properties, tables and Python, and the failures."""

import pytest

from probeplan.llm.parsing import (
    ParseFailure, code_blocks, extract_python, markdown_tables, normalize_name, parse_goal_table, parse_object_list,
    parse_property, section,
)
from probeplan.model import Property


# --------------------------------------------------------------------------------------------- object lists

def test_object_line_between_dashes_with_prose_around():
    text = """Sure! Here is my answer.
---template start---
Answer
---
object: red_3D_polyhedron, yellow_3D_cuboid, black_1D_line # no duplicates here
---

Descriptions about objects in the scene
The red_3D_cuboid-looking thing is actually a polyhedron.
---template end---"""
    assert parse_object_list(text) == ["red_3D_polyhedron", "yellow_3D_cuboid", "black_1D_line"]


def test_object_line_in_bold_with_quotes_brackets_and_odd_case():
    text = "**Objects:** ['Red_3d_Cuboid', \"white_3D_cylinder\", `blue_2D_rectangle`]."
    assert parse_object_list(text) == ["red_3D_cuboid", "white_3D_cylinder", "blue_2D_rectangle"]


def test_object_label_followed_by_bullets():
    text = "Answer\n---\nobject:\n- green_3D_cylinder\n- gray_1D_line\n---\n"
    assert parse_object_list(text) == ["green_3D_cylinder", "gray_1D_line"]


def test_bullet_list_without_label_stops_at_first_non_name_bullet():
    text = """The objects are:
1. transparent_2D_circle — a film disc
2. beige_1D_line
3. brown_3D_cylinder

Notes:
- brown_3D_cylinder is soft-looking
"""
    assert parse_object_list(text) == ["transparent_2D_circle", "beige_1D_line", "brown_3D_cylinder"]


def test_bare_comma_separated_line():
    assert parse_object_list("I see:\nred_3D_cuboid, red_3D_cuboid\nthat's all") == ["red_3D_cuboid", "red_3D_cuboid_2"]


def test_duplicates_are_renumbered_in_order():
    text = "object: red_3D_cuboid_2, white_3D_cuboid, red_3D_cuboid, red_3D_cuboid"
    assert parse_object_list(text) == ["red_3D_cuboid", "white_3D_cuboid", "red_3D_cuboid_2", "red_3D_cuboid_3"]


def test_contradictory_dimension_and_shape_is_a_failure_naming_the_rule():
    with pytest.raises(ParseFailure, match="'loop' is not a 1D shape"):
        parse_object_list("object: black_1D_loop, red_3D_cuboid")


def test_malformed_names_are_all_reported():
    with pytest.raises(ParseFailure) as e:
        parse_object_list("object: light blue_3D_cuboid, red_cuboid")
    assert "contains a space" in e.value.reason and "malformed object name 'red_cuboid'" in e.value.reason


def test_wrong_count_and_missing_list():
    with pytest.raises(ParseFailure, match="listed 2 objects but the scene has 3"):
        parse_object_list("object: red_3D_cuboid, white_3D_cuboid", expected_count=3)
    with pytest.raises(ParseFailure, match="no object list found"):
        parse_object_list("I am not sure what is on the table.")


def test_normalize_name():
    assert normalize_name("  '**Black_1d_Line**' ") == "black_1D_line"
    assert normalize_name("red-3D-cuboid_2") == "red_3D_cuboid_2"
    with pytest.raises(ParseFailure):
        normalize_name("red_4D_cuboid")


# ----------------------------------------------------------------------------------------------- properties

@pytest.mark.parametrize("line, prop", [
    ("- Property: 'is_plastic'", Property.PLASTIC),
    ("- Property: `is_rigid'", Property.RIGID),        # the paper's own mixed quotes
    ('- Property: "is_foldable"', Property.FOLDABLE),
    ("- Property: “is_compressible”", Property.COMPRESSIBLE),
    ("- Property: ‘is_bendable’", Property.BENDABLE),
    ("- **Property:** `is_plastic`", Property.PLASTIC),
    ("Property = compressible", Property.COMPRESSIBLE),
    ("property: Is Rigid", Property.RIGID),
])
def test_property_in_any_quoting(line, prop):
    answer = f"1. Reasoning\n    - It deformed.\n\n2. Result\n    {line}\n---template end---"
    assert parse_property(answer) is prop


def test_the_last_property_label_wins():
    answer = "The template says Property: '' to fill.\n1. Reasoning\n - x\n2. Result\n - Property: 'is_rigid'"
    assert parse_property(answer) is Property.RIGID


def test_result_section_without_label():
    answer = "1. Reasoning\n - It never changed shape, so is_compressible is ruled out.\n2. Result\n - is_rigid"
    assert parse_property(answer) is Property.RIGID


def test_property_outside_the_allowed_set_and_none_at_all():
    with pytest.raises(ParseFailure, match="'is_foldable' is not a possible answer here"):
        parse_property("Property: 'is_foldable'", [Property.RIGID, Property.COMPRESSIBLE, Property.PLASTIC])
    with pytest.raises(ParseFailure, match="no property found"):
        parse_property("It is hard to tell from these images.")
    with pytest.raises(ParseFailure, match="no property found"):
        parse_property("2. Result\n - is_rigid or is_plastic, I cannot decide")


def test_section_reads_up_to_the_next_heading():
    text = "1. Reasoning\n    - first\n    - second\n\n2. Result\n    - Property: 'is_rigid'"
    assert section(text, "reasoning", until=("result",)) == "- first\n    - second"
    assert section(text, "conclusion") is None


# --------------------------------------------------------------------------------------------- tables

def test_tables_with_and_without_outer_pipes_and_separators():
    text = """### 1. Goal Table
```
| Index | Name | Packed
|-------|------|-------
|   0   | white_3D_cuboid | True
|   1   | black_1D_line |  True  | extra
```
Some notes."""
    [t] = markdown_tables(text)
    assert t.header == ["Index", "Name", "Packed"]
    assert t.rows == [["0", "white_3D_cuboid", "True"], ["1", "black_1D_line", "True"]]


def test_goal_table_must_list_exactly_the_objects():
    good = "| Index | Name | Packed |\n|---|---|---|\n| 0 | `a_1D_line` | True |\n| 1 | b_1D_line | True |"
    t = parse_goal_table(good, ["a_1D_line", "b_1D_line"])
    assert [r[1] for r in t.rows] == ["a_1D_line", "b_1D_line"]
    assert t.to_markdown().splitlines()[0].startswith("| Index | Name")
    with pytest.raises(ParseFailure, match="missing c_1D_line"):
        parse_goal_table(good, ["a_1D_line", "b_1D_line", "c_1D_line"])
    with pytest.raises(ParseFailure, match="no Name column"):
        parse_goal_table("| Index | Packed |\n| 0 | True |", ["a_1D_line"])
    with pytest.raises(ParseFailure, match="no Markdown table"):
        parse_goal_table("All objects go in the bin.", ["a_1D_line"])


# --------------------------------------------------------------------------------------------- Python

def test_python_in_a_tagged_fence_with_prose_around():
    text = "Here you go:\n```python\nx = 1\nprint(x)\n```\nThis prints 1."
    assert extract_python(text) == "x = 1\nprint(x)"


def test_python_in_an_untagged_fence_and_an_unterminated_one():
    assert extract_python("```\ny = 2\n```") == "y = 2"
    assert extract_python("Code:\n```py\ndef f():\n    return 3\n") == "def f():\n    return 3"


def test_unterminated_fence_with_prose_and_a_stray_closer_after_the_code():
    text = "```python\nclass A:\n    pass\n'''\nReason:\nA is empty because nothing is needed.\n---template end---"
    assert extract_python(text, wants=("class A",)) == "class A:\n    pass"


def test_indented_methods_are_dedented():
    text = "```python\n    def pick(self, obj, box):\n        print(f\"pick {obj.name}\")\n```"
    assert extract_python(text).startswith("def pick(self, obj, box):")


def test_the_block_with_the_wanted_text_is_chosen():
    text = "```python\nprint('example')\n```\nand the answer:\n```python\nclass Action:\n    pass\n```"
    assert extract_python(text, wants=("class Action",)) == "class Action:\n    pass"


def test_unfenced_code_after_prose():
    text = "The plan is below.\nif __name__ == \"__main__\":\n    print('go')\nThat is all."
    assert extract_python(text, wants=("__main__",)) == "if __name__ == \"__main__\":\n    print('go')"


def test_syntax_error_and_missing_code_are_failures():
    with pytest.raises(ParseFailure, match="syntax error at line 2"):
        extract_python("```python\nclass Action:\ndef pick(self):\n    pass\n```", wants=("class Action",))
    with pytest.raises(ParseFailure, match="no Python code found"):
        extract_python("I would pick the sponge first.")
    with pytest.raises(ParseFailure, match="must contain 'class Box'"):
        extract_python("```python\nx = 1\n```", wants=("class Box",), what="Python code")


def test_code_blocks_keep_languages():
    blocks = code_blocks("```text\nhello\n```\n~~~python\nz = 0\n~~~\n")
    assert blocks == [("text", "hello"), ("python", "z = 0")]


def test_mangled_answers_fail_only_as_parse_failures():
    """Real answers cut short, with lines dropped or fences broken: every parser either succeeds or raises
    ParseFailure (which becomes a correction), never anything else."""
    import json
    import random
    from pathlib import Path

    from probeplan import dataset
    from probeplan.llm.script import (
        check_action_class, check_instantiations, check_object_classes, check_plan_block, object_schema,
    )

    objects = dataset.instance_task(15).objects
    names = [o.name for o in objects]
    cassette = json.loads((Path(__file__).parent / "fixtures" / "cassettes" / "instance15_replan.json").read_text())
    answers = [a for stage in cassette["responses"].values() for a in stage]
    obj_src = check_object_classes(extract_python(cassette["responses"]["predicates"][0], wants=("class Object",)),
                                   objects)
    schema = object_schema(obj_src)
    parsers = [
        parse_object_list, parse_property, lambda t: parse_goal_table(t, names),
        lambda t: check_object_classes(extract_python(t, wants=("class Object", "class Box")), objects),
        lambda t: check_action_class(extract_python(t, wants=("def pick",))),
        lambda t: check_instantiations(extract_python(t, wants=("Object(",)), objects, schema),
        lambda t: check_plan_block(extract_python(t, wants=("__main__",))),
    ]
    rng = random.Random(5)
    outcomes = {"ok": 0, "failure": 0}
    for _ in range(300):
        lines = rng.choice(answers).splitlines()
        op = rng.randrange(4)
        if op == 0:
            lines = lines[:rng.randrange(len(lines) + 1)]
        elif op == 1:
            lines = [ln for ln in lines if rng.random() > 0.2]
        elif op == 2:
            lines = [ln.replace("```", rng.choice(["", "``", "'''", "~~~"])) for ln in lines]
        else:
            lines = [ln[:rng.randrange(len(ln) + 1)] if rng.random() < 0.3 else ln for ln in lines]
        text = "\n".join(lines)
        for parse in parsers:
            try:
                parse(text)
                outcomes["ok"] += 1
            except ParseFailure:
                outcomes["failure"] += 1
    assert outcomes["ok"] > 50 and outcomes["failure"] > 50
