"""The Python package against the repository's maps and worlds: build, plan, validate,
repair, segment, and errors as exceptions naming the file."""

import json
import pathlib
import threading

import numpy
import pytest

import hipawo

REPO = pathlib.Path(__file__).resolve().parents[3]
HOUSE = str(REPO / "maps" / "aws_small_house" / "map.yaml")
FIGURE6 = str(REPO / "domains" / "worlds" / "figure6.ron")
OFFICE = str(REPO / "domains" / "worlds" / "office.ron")


def test_a_world_from_a_shared_map_plans_and_validates():
    world = hipawo.build_world(HOUSE)
    assert world.node_count > 50
    assert len(world.rooms) >= 2
    start = world.to_dict()["robot"]["node"]
    far = world.to_dict()["nodes"][-1]["name"]
    assert far != start
    plan = world.plan(f"At({far})")
    assert plan.status == "found"
    assert plan.primitives[-1][0] == "Goto" and plan.primitives[-1][1][0] == far
    checked = world.validate(plan)
    assert checked["valid"], checked
    assert checked["distance"] > 0


def test_the_figure6_plan_is_the_commands():
    world = hipawo.load_world(FIGURE6)
    plan = world.plan("Reported(cup)")
    assert [a for a, _ in plan.primitives] == [
        "Goto", "Goto", "RecgObject", "Turn", "Goto", "Goto", "Speak"]
    assert plan.tree["action"] == "FindObjandReport(cup)"
    assert plan.stats["subproblems"] == 7
    assert json.loads(plan.to_json())["status"] == "found"
    again = hipawo.Plan.from_json(plan.to_json())
    assert again.primitives == plan.primitives
    for planner in ["hp", "ca"]:
        assert world.validate(world.plan("Reported(cup)", planner=planner))["valid"]


def test_a_plan_broken_by_a_change_is_repaired_and_validates():
    world = hipawo.load_world(OFFICE)
    plan = world.plan("Reported(cup)")
    repaired = world.repair(plan, 6, {"blocked_edges": [["n90", "n95"]]})
    assert repaired.status == "found"
    assert repaired.primitives[:6] == plan.primitives[:6]
    record = json.loads(repaired.to_json())
    assert record["done"] == 6
    assert all(s["level"] == 1 for s in record["repaired"][0]["subtrees"])


def test_rooms_segmented_as_an_array():
    labels, segments = hipawo.segment_rooms(HOUSE)
    assert isinstance(labels, numpy.ndarray) and labels.ndim == 2
    assert labels.shape == (500, 500)
    ids = set(numpy.unique(labels).tolist()) - {0}
    assert ids == {s["id"] for s in segments if s["cells"] > 0}
    for s in segments:
        assert s["cells"] == int((labels == s["id"]).sum())
        assert s["area_m2"] > 0
    # Every room of the world built from the same map is some segment's.
    rooms = set(hipawo.build_world(HOUSE).rooms)
    assert rooms <= {s["room"] for s in segments}
    # Row 0 is the image's top row: the PGM's free cells are the labelled ones.
    pgm = (REPO / "maps" / "aws_small_house" / "map.pgm").read_bytes()
    header_end = pgm.index(b"255\n") + 4
    image = numpy.frombuffer(pgm[header_end:], dtype=numpy.uint8).reshape(500, 500)
    assert (labels[image < 50] == 0).all(), "occupied cells carry no segment"


def test_errors_are_exceptions_naming_the_file(tmp_path):
    with pytest.raises(hipawo.InputError) as e:
        hipawo.load_world(str(tmp_path / "missing.ron"))
    assert "missing.ron" in str(e.value) and e.value.file.endswith("missing.ron")
    bad = tmp_path / "bad.ron"
    bad.write_text("(\n  rooms: [\"r1\"],\n  spaces: [(name: \"s1\" room: \"r1\")],\n)")
    with pytest.raises(hipawo.InputError) as e:
        hipawo.load_world(str(bad))
    assert e.value.line == 3 and e.value.column is not None
    world = hipawo.load_world(FIGURE6)
    with pytest.raises(hipawo.InputError, match="teapot"):
        world.plan("Reported(teapot)")
    with pytest.raises(hipawo.InputError, match="planner"):
        world.plan("Reported(cup)", planner="magic")
    with pytest.raises(hipawo.InputError, match="map.yaml"):
        hipawo.build_world(str(tmp_path / "map.yaml"))


def test_no_plan_is_an_answer_not_an_error():
    world = hipawo.load_world(FIGURE6)
    plan = world.plan("Reported(cup)")
    repaired = world.repair(plan, 1, {"blocked_edges": [["n5", "n7"]]})
    assert repaired.status == "no_plan" and repaired.reason
    assert not world.validate(repaired)["valid"]


def test_planning_releases_the_interpreter():
    world = hipawo.load_world(OFFICE)
    results = []
    threads = [threading.Thread(target=lambda: results.append(world.plan("Reported(cup)").status))
               for _ in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert results == ["found"] * 4


def test_the_viewer_page_as_the_command_writes_it(tmp_path):
    world = hipawo.build_world(HOUSE)
    far = world.to_dict()["nodes"][-1]["name"]
    plan = world.plan(f"At({far})")
    out = tmp_path / "view.html"
    html = world.view(plan, map_yaml=HOUSE, out=str(out))
    assert out.read_text() == html
    start = html.index('<script type="application/json" id="data">')
    body = html[html.index(">", start) + 1:html.index("</script>", start)]
    data = json.loads(body)
    assert len(data["nodes"]["name"]) == world.node_count
    assert data["map"]["png"] and data["plan"]["primitives"][-1].startswith(f"Goto({far}")
    with pytest.raises(hipawo.InputError, match="nomap.yaml"):
        world.view(map_yaml=str(tmp_path / "nomap.yaml"))
