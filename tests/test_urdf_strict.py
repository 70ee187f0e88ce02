"""URDF text that cannot be right is refused before yourdfpy sees it, and nothing is printed:
malformed XML (with the parser's own reason and line), a DOCTYPE, duplicate names,
non-finite origins, and files with too many roots (refused early, their names listed up to a
cap). Expected lines and counts come from how each text is built."""

from __future__ import annotations

import logging

import pytest

import planarik
from planarik.urdf import URDFError

pytest.importorskip("yourdfpy")
pytest.importorskip("lxml")

# Two continuous joints 1 apart and a tool 1 further: a valid two-link arm, one element a line.
ARM = """<robot name="two">
<link name="a"/>
<link name="b"/>
<link name="c"/>
<link name="tool"/>
<joint name="j1" type="continuous"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/></joint>
<joint name="j2" type="continuous"><parent link="b"/><child link="c"/>
<origin xyz="1 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/></joint>
<joint name="jt" type="fixed"><parent link="c"/><child link="tool"/><origin xyz="1 0 0"/></joint>
</robot>"""
LINES = ARM.count("\n") + 1


@pytest.fixture
def silent(capfd, caplog):
    """Asserts, after the test, that nothing reached stdout, stderr or a logger."""
    caplog.set_level(logging.DEBUG)
    yield
    out, err = capfd.readouterr()
    assert (out, err) == ("", "")
    assert [r.getMessage() for r in caplog.records] == []


def _refused(text, match, joint=None, **kwargs):
    with pytest.raises(URDFError, match=match) as info:
        planarik.PlanarArm.from_urdf(text, **kwargs)
    assert info.value.joint == joint
    return info.value


def test_the_valid_file_reads_silently(silent):
    arm = planarik.PlanarArm.from_urdf(ARM)
    assert arm.lengths.tolist() == [1.0, 1.0]


# --- not well-formed: the parser's reason and line -------------------------------------------


@pytest.mark.parametrize(
    ("text", "reason"),
    [
        (ARM + "\ngarbage<", f"Extra content at the end of the document, line {LINES + 1}"),
        (ARM.replace("</robot>", ""), f"Premature end of data in tag robot line 1, line {LINES}"),
        (b"this is not xml", "Start tag expected, '<' not found, line 1"),
        # 100,000-deep nesting inside <robot>, on line 2: libxml2 stops at depth 256
        (
            ARM.replace("\n", "\n" + "<x>" * 100_000 + "</x>" * 100_000, 1),
            "Excessive depth in document: 256, .*, line 2",
        ),
        (ARM.replace('name="c"/>', 'name="c">'), "Opening and ending tag mismatch: link line 4"),
    ],
    ids=["trailing-garbage", "unclosed-root", "not-xml", "deep-nesting", "tag-mismatch"],
)
def test_malformed_xml_is_refused_with_the_parsers_reason(silent, text, reason):
    _refused(text, f"the URDF given is not well-formed XML: {reason}")


def test_a_malformed_file_is_named(silent, tmp_path):
    path = tmp_path / "bad.urdf"
    path.write_text(ARM + "\ngarbage<")
    _refused(path, f"URDF file {path} is not well-formed XML: Extra content .* line {LINES + 1}")


def test_the_root_element_must_be_a_named_robot(silent):
    _refused(ARM.replace("<robot", "<robo").replace("</robot>", "</robo>"), "<robo>, not <robot>")
    _refused(ARM.replace('<robot name="two">', "<robot>"), "<robot> has no name")


# --- entities: refused, never expanded or fetched --------------------------------------------


def _laughs(where):
    """A billion laughs: e9 is 10**9 "ha"s, used where given."""
    levels = ['<!ENTITY e0 "ha">'] + [
        f'<!ENTITY e{k} "{f"&e{k - 1};" * 10}">' for k in range(1, 10)
    ]
    text = f"<!DOCTYPE robot [{''.join(levels)}]>\n" + ARM
    return (
        text.replace('"two"', '"&e9;"')
        if where == "attribute"
        else text.replace('<link name="a"/>', '<link name="a">&e9;</link>')
    )


@pytest.mark.parametrize("where", ["attribute", "text"])
def test_a_billion_laughs_is_refused_unexpanded(silent, where):
    # libxml2 stops at its amplification limit (checking the entities' content even where it
    # does not substitute them): its reason is the refusal
    _refused(_laughs(where), "not well-formed XML: Maximum entity amplification factor exceeded")


def test_a_harmless_entity_and_any_doctype_are_refused(silent):
    text = '<!DOCTYPE robot [<!ENTITY n "two">]>\n' + ARM.replace('"two"', '"&n;"')
    _refused(text, r"the URDF given has a DOCTYPE declaring entities \('n'\): planarik reads")
    # lxml's get() would return the default name "zz" of a link that has none in the file
    defaults = '<!DOCTYPE robot [<!ATTLIST link name CDATA "zz">]>\n'
    _refused(defaults + ARM.replace('<link name="b"/>', "<link/>"), "has a DOCTYPE: planarik")
    external = '<!DOCTYPE robot SYSTEM "http://example.invalid/robot.dtd">\n'
    _refused(external + ARM, "the URDF given has a DOCTYPE: planarik reads URDF without DTDs")
    _refused("<!DOCTYPE robot>\n" + ARM, "the URDF given has a DOCTYPE: planarik")


@pytest.mark.parametrize("where", ["attribute", "text"])
def test_an_external_entity_is_refused_and_not_read(silent, tmp_path, where):
    secret = tmp_path / "secret.txt"
    secret.write_text("do-not-read")
    text = f'<!DOCTYPE robot [<!ENTITY x SYSTEM "{secret.as_uri()}">]>\n' + ARM
    if where == "attribute":
        text = text.replace('"two"', '"&x;"')
        match = "not well-formed XML: Attribute references external entity 'x', line 2"
    else:
        text = text.replace('<link name="a"/>', '<link name="a">&x;</link>')
        match = r"has a DOCTYPE declaring entities \('x'\)"
    error = _refused(text, match)
    assert "do-not-read" not in str(error)


def test_an_undeclared_entity_is_the_parsers_error(silent):
    _refused(ARM.replace('"two"', '"&x;"'), "not well-formed XML: Entity 'x' not defined, line 1")


# --- names and elements ----------------------------------------------------------------------


def test_duplicate_link_and_joint_names_are_refused_naming_them(silent):
    twice = ARM.replace('<link name="c"/>', '<link name="c"/>\n<link name="c"/>')
    _refused(twice, r"two <link> elements are named 'c' \(lines 4 and 5\)", "c")
    second = '<joint name="j2" type="fixed"><parent link="a"/><child link="tool"/></joint>\n'
    _refused(
        ARM.replace("</robot>", second + "</robot>"),
        rf"two <joint> elements are named 'j2' \(lines 7 and {LINES}\)",
        "j2",
    )


def test_a_link_or_joint_without_its_names_is_refused(silent):
    _refused(ARM.replace('<link name="b"/>', "<link/>"), "the <link> on line 3 has no name")
    _refused(ARM.replace('<joint name="j1"', "<joint"), "the <joint> on line 6 has no name")
    _refused(
        ARM.replace('<parent link="a"/>', "<parent/>"), "joint 'j1' has no <parent link=", "j1"
    )
    _refused(ARM.replace('<child link="tool"/>', ""), "joint 'jt' has no <child link=", "jt")


# --- origins ---------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("old", "new", "shown"),
    [
        ('xyz="1 0 0" rpy', 'xyz="nan 0 0" rpy', "xyz 'nan 0 0'"),
        ('rpy="0 0 0"', 'rpy="0 inf 0"', "rpy '0 inf 0'"),
        ('rpy="0 0 0"', 'rpy="0 0 -Infinity"', "rpy '0 0 -Infinity'"),
        ('xyz="1 0 0" rpy', 'xyz="1 0" rpy', "xyz '1 0'"),
        ('xyz="1 0 0" rpy', 'xyz="1 0 zero" rpy', "xyz '1 0 zero'"),
    ],
)
def test_an_origin_that_is_not_three_finite_numbers_is_refused(silent, old, new, shown):
    assert old in ARM
    _refused(ARM.replace(old, new), f"joint 'j2': its origin's {shown} is not 3 finite", "j2")


# --- many roots: refused before yourdfpy builds its model, listed up to a cap -----------------


def _loose_links(count):
    loose = "".join(f'<link name="u{k}"/>' for k in range(count))
    return ARM.replace("</robot>", loose + "</robot>")


def test_many_root_links_are_listed_up_to_five(silent):
    count = 20_000  # with 'a', 20,001 roots: five listed, 19,996 counted
    shown = r"\('a', 'u0', 'u1', 'u2', 'u3' and 19,996 more\)"
    _refused(_loose_links(count), rf"the file has 20,001 root links {shown}; pass base=")


def test_many_root_links_are_refused_before_yourdfpy_builds_a_model(silent, monkeypatch):
    import yourdfpy

    def no_model(*args, **kwargs):
        raise AssertionError("yourdfpy.URDF was built")

    monkeypatch.setattr(yourdfpy, "URDF", no_model)
    _refused(_loose_links(10), "the file has 11 root links")


def test_a_wide_branch_is_listed_up_to_five(silent):
    fan = "".join(
        f'<link name="f{k}"/><joint name="g{k}" type="fixed"><parent link="c"/>'
        f'<child link="f{k}"/></joint>'
        for k in range(9)
    )
    _refused(
        ARM.replace("</robot>", fan + "</robot>"),
        r"branches at link 'c' \(joints 'jt', 'g0', 'g1', 'g2', 'g3' and 5 more\)",
        "jt",
    )
