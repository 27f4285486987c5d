# Tests of the static figure gallery (out/index.html).
import json
import re
from html.parser import HTMLParser
from pathlib import Path
from urllib.parse import unquote

import pytest

from drake_manip.figures.runner import run_figure
from drake_manip.output.gallery import gallery_html, load_summaries, write_gallery
from figure_fixtures import pd_goal_figure


class Page(HTMLParser):
    """Collects, per figure section, the pictures, links and text; and every tag used."""

    def __init__(self, text):
        super().__init__()
        self.tags, self.sections, self.order = [], {}, []
        self._current, self._depth = None, 0
        self.head_text = []
        self.feed(text)

    def handle_starttag(self, tag, attrs):
        attrs = dict(attrs)
        self.tags.append((tag, attrs))
        if tag == "section":
            self._current = attrs["id"]
            self.order.append(self._current)
            self.sections[self._current] = {"img": [], "a": [], "text": []}
        elif self._current and tag == "img":
            self.sections[self._current]["img"].append(attrs["src"])
        elif self._current and tag == "a":
            self.sections[self._current]["a"].append(attrs["href"])

    def handle_endtag(self, tag):
        if tag == "section":
            self._current = None

    def handle_data(self, data):
        if self._current:
            self.sections[self._current]["text"].append(data)
        else:
            self.head_text.append(data)

    def text(self, section):
        return " ".join(" ".join(self.sections[section]["text"]).split())


@pytest.fixture(scope="module")
def out(tmp_path_factory):
    root = tmp_path_factory.mktemp("out")
    run_figure(pd_goal_figure("test_late", "7.12", title="Tracking <b>&amp; more</b>",
                              wrong_by=0.25), root, duration=0.3)
    run_figure(pd_goal_figure("test_early", "7.9"), root, duration=0.3, omega=6.0)
    (root / "test_early" / "replay.html").write_text("<html>replay</html>")
    (root / "test_early" / "meshcat arm.html").write_text("<html>replay 2</html>")
    (root / "not_a_figure").mkdir()
    (root / "not_a_figure" / "notes.txt").write_text("")
    write_gallery(root)
    return root


@pytest.fixture(scope="module")
def page(out):
    return Page((out / "index.html").read_text(encoding="utf-8"))


def test_one_section_per_figure_in_chapter_order(page):
    assert page.order == ["test_early", "test_late"]


def test_every_link_is_a_relative_file_in_the_output_folder(out, page):
    refs = [a.get("src") or a.get("href") for tag, a in page.tags if tag in ("img", "a")]
    assert refs
    for ref in refs:
        if ref.startswith("#"):
            assert ref[1:] in page.sections
            continue
        assert not re.match(r"^[a-z]+:|^/", ref), ref
        assert (out / unquote(ref)).is_file(), ref


def test_nothing_is_fetched_from_outside(out):
    text = (out / "index.html").read_text()
    tags = {tag for tag, _ in Page(text).tags}
    assert not tags & {"script", "link", "iframe", "object", "embed"}
    assert "http://" not in text and "https://" not in text
    assert "@import" not in text and "url(" not in text


def test_each_section_shows_diagram_plot_logs_and_replays(page):
    early = page.sections["test_early"]
    assert "test_early/diagram.svg" in early["img"]
    assert "test_early/response.png" in early["img"]
    assert "test_early/pd.npz" in early["a"]
    assert "test_early/replay.html" in early["a"]
    assert "test_early/meshcat%20arm.html" in early["a"]
    late = page.sections["test_late"]
    assert "test_late/pd.npz" in late["a"]
    assert not [a for a in late["a"] if a.endswith(".html")]


def test_the_table_shows_the_summary_values(out, page):
    for name in ("test_early", "test_late"):
        summary = json.loads((out / name / "summary.json").read_text())
        text = page.text(name)
        (c,) = summary["comparisons"]
        assert f"{c['predicted']:.6g}" in text and f"{c['measured']:.6g}" in text
        assert c["quantity"] in text and "(7.36)" in text
        assert ("yes" if c["agrees"] else "no") in text.split()
        assert f"Section {summary['section']}" in text
    assert json.loads((out / "test_early" / "summary.json").read_text())["notes"]["omega"] == 6.0
    assert "omega 6.0" in page.text("test_early")


def test_the_overview_counts_the_predictions_met(page):
    head = " ".join(" ".join(page.head_text).split())
    assert "2 figures; 1 of 2 predictions of the chapter met by the simulation." in head


def test_titles_are_escaped(out, page):
    assert "Tracking <b>&amp; more</b>" in page.text("test_late")
    assert not [t for t, _ in page.tags if t == "b"]


def test_names_select_the_figures(out):
    page = Page(gallery_html(out, names=["test_late"]))
    assert page.order == ["test_late"]
    with pytest.raises(ValueError, match="no summary for figure"):
        gallery_html(out, names=["not_a_figure"])


def test_load_summaries_reads_the_folders(out):
    summaries = load_summaries(out)
    assert [s["name"] for s in summaries] == ["test_early", "test_late"]
    assert summaries[0]["folder"] == out / "test_early"


def test_bad_output_folder(tmp_path):
    with pytest.raises(ValueError, match="out_dir must be an existing folder"):
        write_gallery(tmp_path / "missing")
    (tmp_path / "broken").mkdir()
    (tmp_path / "broken" / "summary.json").write_text("{not json")
    with pytest.raises(ValueError, match="summary.json is not valid JSON"):
        write_gallery(tmp_path)


def test_a_figure_without_pictures_still_gets_a_section(tmp_path):
    folder = tmp_path / "bare"
    folder.mkdir()
    (folder / "summary.json").write_text(json.dumps(dict(
        name="bare", number="7.4", title="bare", section="7.4", equations=[], comparisons=[])))
    page = Page(Path(write_gallery(tmp_path)).read_text())
    assert page.order == ["bare"]
    assert "not written" in page.text("bare") and "No prediction" in page.text("bare")
