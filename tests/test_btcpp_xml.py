"""BehaviorTree.CPP v4 XML (Groot2) interop: every bundled tree round-trips, and imports are still checked."""

from __future__ import annotations

import xml.etree.ElementTree as ET

import pytest
import yaml

from bt_vla.btcpp_xml import ConvertError, from_xml, import_trees, to_xml
from tests.conftest import TREES, run_cli


@pytest.mark.parametrize("path", sorted(TREES.glob("*.yaml")), ids=lambda p: p.stem)
def test_every_bundled_tree_round_trips_through_xml(path):
    original = yaml.safe_load(path.read_text())
    back = from_xml(to_xml([original], main=original["name"]))
    assert back == [original]


def test_the_xml_is_btcpp_v4_with_a_nodes_model(tmp_path):
    out = tmp_path / "place.xml"
    proc = run_cli("convert", "place", "--to", "btcpp-xml", "--out", str(out))
    assert proc.returncode == 0, proc.stderr
    root = ET.parse(out).getroot()
    assert root.tag == "root" and root.get("BTCPP_format") == "4" and root.get("main_tree_to_execute") == "place"
    assert [t.get("ID") for t in root.findall("BehaviorTree")] == ["place", "pick_up"]  # the subtree it calls
    model = root.find("TreeNodesModel")
    declared = {e.get("ID"): e.tag for e in model}
    assert declared["reachable"] == "Condition" and declared["move_to"] == "Action"
    assert declared["safety"] == "Decorator" and declared["place"] == "SubTree"
    ports = {p.get("name") for p in model.find("Condition[@ID='reachable']").findall("input_port")}
    assert ports == {"object", "for"}
    tree = root.find("BehaviorTree[@ID='place']")
    assert tree.find(".//SubTree").attrib == {"ID": "pick_up", "target": "{target}"}
    assert tree.find(".//Timeout").get("msec") == "30000"
    assert tree[0].tag == "Fallback" and tree[0].get("name") == "place_or_hold"


def test_an_import_back_to_yaml_loads_as_a_tree(tmp_path):
    xml = tmp_path / "place.xml"
    run_cli("convert", "place", "--to", "btcpp-xml", "--out", str(xml))
    out = tmp_path / "trees"
    out.mkdir()
    proc = run_cli("convert", str(xml), "--from", "btcpp-xml", "--out", str(out))
    assert proc.returncode == 0, proc.stderr
    assert sorted(p.name for p in out.iterdir()) == ["pick_up.yaml", "place.yaml"]
    assert yaml.safe_load((out / "place.yaml").read_text()) == yaml.safe_load((TREES / "place.yaml").read_text())
    check = run_cli("check", str(out))
    assert check.returncode == 0, check.stdout + check.stderr


def test_an_import_that_drops_a_safety_guard_is_refused(tmp_path):
    text = to_xml([yaml.safe_load((TREES / "pick_up.yaml").read_text())], main="pick_up")
    root = ET.fromstring(text)
    parent = next(e for e in root.iter() if any(c.tag == "safety" and c.find("Timeout") is not None for c in e))
    guard = next(c for c in parent if c.tag == "safety")
    parent.insert(list(parent).index(guard), guard[0])  # the motion, now unguarded
    parent.remove(guard)
    edited = tmp_path / "edited.xml"
    edited.write_text(ET.tostring(root, encoding="unicode"))
    proc = run_cli("convert", str(edited), "--from", "btcpp-xml")
    assert proc.returncode == 2
    assert "has no safety decorator above it" in proc.stderr and "edited.xml: pick_up" in proc.stderr


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("<root BTCPP_format='4'><BehaviorTree ID='t'><jump/></BehaviorTree></root>", "unknown node <jump>"),
        ("<root BTCPP_format='3'><BehaviorTree ID='t'><confidence/></BehaviorTree></root>", "only version 4"),
        ("<root><BehaviorTree ID='t'><holding object='a' grip='b'/></BehaviorTree></root>", "no parameter 'grip'"),
        ("<root><BehaviorTree ID='t'><Sequence><confidence/></Sequence></BehaviorTree></root>", ""),
        ("<!DOCTYPE x [<!ENTITY a 'b'>]><root/>", "DOCTYPE and entity declarations are not accepted"),
        ("<root><BehaviorTree", "not well-formed XML"),
        ("<tree/>", "must be <root>"),
        ("<root><BehaviorTree ID='t'><safety/></BehaviorTree></root>", "<safety> needs exactly one child"),
        ("<root><BehaviorTree ID='t'><confidence><hold_position/></confidence></BehaviorTree></root>", "is a leaf"),
    ],
)
def test_malformed_xml_is_refused_with_a_message(text, message):
    if not message:  # well-formed and known nodes: it parses (the tree loader then judges it)
        assert from_xml(text)[0]["root"] == {"sequence": {"memory": True, "children": [{"confidence": {}}]}}
        return
    with pytest.raises(ConvertError, match=message.replace("(", r"\(")):
        from_xml(text, "t.xml")


def test_import_keeps_types_of_parameters():
    text = (
        "<root><BehaviorTree ID='t'><Fallback><safety guards='estop;workspace'><Timeout msec='2500'>"
        "<retreat distance='0.05'/></Timeout></safety><safety><hold_position/></safety></Fallback></BehaviorTree>"
        "</root>"
    )
    (tree,) = from_xml(text)
    guarded = tree["root"]["fallback"]["children"][0]["safety"]
    assert guarded["guards"] == ["estop", "workspace"]
    assert guarded["child"]["timeout"]["seconds"] == 2.5
    assert guarded["child"]["timeout"]["child"] == {"retreat": {"distance": 0.05}}


def test_import_trees_checks_against_the_tree_folder(tmp_path):
    text = to_xml([yaml.safe_load((TREES / "place.yaml").read_text())], main="place")  # calls pick_up, not included
    assert set(import_trees(text, "place.xml", TREES)) == {"place"}  # pick_up comes from the folder
    with pytest.raises(ConvertError, match="pick_up"):
        import_trees(text, "place.xml", tmp_path)  # an empty folder: the subtree is missing
