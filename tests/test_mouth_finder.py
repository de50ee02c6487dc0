"""The mouth finder's profile pieces: the lower lip's outer edge, the dark inside of an
open mouth, a parted mouth's corner wedges and valleys (synthetic windows), and the corners of
the shared smiling target photo."""
import cv2
import numpy as np
import pytest

import shared_data as D
from streamface.vision import mouth
from streamface.vision import mouth_corners
from streamface.vision import mouth_opening as MO
from streamface.vision.parts import S

needs_data = pytest.mark.skipif(not D.available(), reason="no ../shared/data")


def column(values, width=9):
    """A window whose every column is the profile `values` (rows)."""
    return np.repeat(np.asarray(values, np.uint8)[:, None], width, axis=1)


def test_the_lower_lip_ends_halfway_down_to_the_skin():
    # inner edge at row 5, lip reddest at rows 8-13, skin from row 16 on
    red = np.r_[np.full(5, 140), np.full(3, 158), np.full(6, 164), 160, 158, np.full(40, 154)]
    edge = mouth.lip_edge(column(red), 4, 5, +1)
    assert edge == pytest.approx(15.0)           # row 14 (160) is above halfway (159), row 15 not
    # the upper lip, going up from its inner edge: the same profile upside down
    up = mouth.lip_edge(column(red[::-1]), 4, len(red) - 1 - 5, -1)
    assert up == pytest.approx(len(red) - 1 - 14)       # the top row still above halfway (row 14 mirrored)
    # a lip no redder than the skin gives no edge
    assert mouth.lip_edge(column(np.full(60, 154)), 4, 5, +1) is None


def test_the_lip_edge_between_rows_where_the_redness_crosses_halfway():
    # the same lower lip, its last row above halfway (159) nearer halfway than the next
    red = np.r_[np.full(5, 140), np.full(3, 158), np.full(6, 164), 161, 155, np.full(40, 154)]
    assert mouth.lip_edge(column(red), 4, 5, +1) == pytest.approx(15.0)      # the row boundary
    # row 14's centre (14.5) at 161, row 15's (15.5) at 155: halfway a third of the way
    assert mouth.lip_edge(column(red), 4, 5, +1, subpixel=True) == pytest.approx(14.5 + 1 / 3)
    up = mouth.lip_edge(column(red[::-1]), 4, len(red) - 1 - 5, -1, subpixel=True)
    assert up == pytest.approx(len(red) - 1 - 14 + 0.5 - 1 / 3)
    # crossing midway between the two rows' centres: the row boundary, as without it
    red[15] = 157
    assert mouth.lip_edge(column(red), 4, 5, +1, subpixel=True) == pytest.approx(15.0)


def test_the_dark_inside_widens_an_opening_found_by_redness():
    # teeth (rows 10-15) found by redness; the dark inside below them (16-21) is as red
    # as a pale lip, the lower lip bright from row 22
    lum = np.r_[np.full(10, 130), np.full(6, 165), np.full(6, 40), np.full(10, 140)].astype(float)
    a, b = MO._dark_inside(lum, 10, 18, 5, 26)     # the redness run reached 2 rows in
    assert (a, b) == (10, 22)
    # the redness's run stopping a row short of the dark inside still takes it in
    lum = np.r_[np.full(10, 130), np.full(6, 120), np.full(6, 40), np.full(10, 140)].astype(float)
    assert MO._dark_inside(lum, 10, 15, 5, 26) == (10, 22)
    # no dark inside (a closed mouth's faint line): unchanged
    lum = np.r_[np.full(10, 130), np.full(6, 120), np.full(16, 135)].astype(float)
    assert MO._dark_inside(lum, 10, 16, 5, 26) == (10, 16)


def test_a_parted_mouths_corner_goes_out_to_its_dark_wedge():
    gray = np.full((int(1.2 * S), int(2 * S)), 170, np.uint8)
    v = int(0.6 * S)
    gray[v - 8:v + 8, 64:110] = 235                       # teeth
    gray[v - 3:v - 1, 55:64] = 40                         # the dark corner wedge, a little higher
    gray[v - 3:v - 1, 30:55] = 150                        # faint shading on into the cheek
    found = (60.5, v + 6.5)                               # where the lips' colour ended
    u, w = mouth.corner_wedge(gray, found, -1, 48)
    assert u == pytest.approx(55.5, abs=1) and abs(w - (v - 2)) <= 1.5
    # not beyond the lips' colour: the limit stops it
    assert mouth.corner_wedge(gray, found, -1, 58)[0] == pytest.approx(58.5, abs=0.6)
    # no wedge: the corner stays
    plain = np.full_like(gray, 170)
    assert mouth.corner_wedge(plain, found, -1, 48) == found


def test_a_parted_mouths_corner_goes_out_along_the_valley_where_the_lips_meet():
    gray = np.full((int(1.2 * S), int(2 * S)), 170, np.uint8)
    v = int(0.6 * S)
    gray[v - 6:v + 6, 60:110] = 30                        # the opening, its end at column 60
    gray[v, 40:60] = 90                                   # the thin seam where the lips meet, to column 40
    gray[v + 1, 30:40] = 90                               # ... a row lower at its tip
    corner = (60.5, v + 0.5)                              # the opening's end
    u, w = mouth.valley_tip(gray, corner, -1, 20)
    reach = int(mouth_corners.VALLEY_REACH * S)           # 8 columns at most
    assert u == pytest.approx(60 - reach + 0.5) and w == pytest.approx(v + 0.5)
    # the lips' colour ending at column 56 stops it VALLEY_PAST_COLOUR * S (3.2 columns) beyond
    assert mouth.valley_tip(gray, corner, -1, 56)[0] == pytest.approx(53.5)
    # a seam fading out: it ends where the valley is too shallow
    faint = gray.copy()
    faint[v, 40:55] = 165
    assert mouth.valley_tip(faint, corner, -1, 20)[0] == pytest.approx(55.5)
    # no valley beyond the opening: the corner stays
    plain = np.full_like(gray, 170)
    assert mouth.valley_tip(plain, corner, -1, 20) == corner
    # and to the right, mirrored
    mirrored = np.ascontiguousarray(gray[:, ::-1])
    u, _ = mouth.valley_tip(mirrored, (gray.shape[1] - 60.5, v + 0.5), +1, gray.shape[1])
    assert u == pytest.approx(gray.shape[1] - 60 + reach - 0.5)


@needs_data
def test_the_smiling_astronauts_corners_are_at_the_ends_of_her_smile():
    # MediaPipe's corners (61, 291) on the photo (static mode, refined landmarks), pixels;
    # her eye distance is 61 px. The lips' colour ends short of them: our corners were
    # 4-6 px inside and 6-8 px low before the wedges.
    from streamface.points import POINT_INDEX
    from streamface.vision.extract import Extractor
    mediapipe = {"mouth_r_corner": (201.8, 139.2), "mouth_l_corner": (245.0, 141.0)}
    img = cv2.imread(str(D.DATA / "photos" / "astronaut.png"))
    fp = Extractor(smooth=False, mouth_corners="colour", parted_corners="wedge", line_local_end=False,
                   settle_acquisition=False).process(img)  # as target.py fits a photo
    for name, xy in mediapipe.items():
        assert np.linalg.norm(fp.points[POINT_INDEX[name]] - xy) < 2.5, name


def test_an_opening_on_bright_teeth_starts_at_the_lips_shadowed_edge():
    # the upper lip's reddest row at 4, its dark edge at 7, teeth from 9
    lum = np.r_[np.full(4, 125), 120, 110, 100, 90, 120, np.full(8, 165)].astype(float)
    assert MO._above_the_teeth(lum, 9, 4) == 7
    # no teeth (the opening's top no brighter than the lip): unchanged
    dark = np.r_[np.full(4, 125), 120, 110, 100, 90, 60, np.full(8, 40)].astype(float)
    assert MO._above_the_teeth(dark, 9, 4) == 9


def test_the_mouth_cavity_shows_the_photos_own_corners_at_its_corners():
    # a smiling photo's points: corners 0.05 above the inner lips' middle
    from streamface.points import POINT_INDEX
    from streamface.target import inside_the_lips
    from streamface.vision.shape import MEAN_SHAPE
    pts = MEAN_SHAPE.copy()
    pts[POINT_INDEX["lip_upper_inner"]] = (0.0, -0.70)
    pts[POINT_INDEX["lip_lower_inner"]] = (0.0, -0.80)
    pts[POINT_INDEX["mouth_r_corner"]] = (-0.3, -0.70)
    pts[POINT_INDEX["mouth_l_corner"]] = (0.3, -0.70)
    cavity = np.array([[-0.3, -0.74], [0.0, -0.70], [0.0, -0.80], [0.3, -0.74]])
    uv = inside_the_lips(cavity, pts)
    assert np.allclose(uv[[0, 3], 1], -0.70)                 # the photo's corners
    assert -0.80 < uv[2, 1] < uv[1, 1] < -0.70                # the middle: inside the opening


def test_the_dark_lines_ends_give_the_corners_first_the_colours_where_there_is_none():
    from streamface.vision import _finder_kernels as FK
    h, w = int(0.5 * S), int(1.2 * S)
    v = int(0.25 * S)
    lips = np.zeros((h, w), bool)
    lips[v - 6:v + 6, int(0.25 * S):int(0.95 * S)] = True      # both lips' colour, ends 0.25 S / 0.95 S
    ends = FK.column_ends(lips, True)
    line = ((0.2 * S, v + 0.5), (1.0 * S, v + 0.5))              # the dark line runs a little further out
    got = mouth._corners(lips, line, ends, 0, 0, v, "line")
    assert got[0] == line[0] and got[1] == line[1]
    got = mouth._corners(lips, line, ends, 0, 0, v, "colour")    # the earlier way: the colour holds both lips
    assert got[0][0] == pytest.approx(0.25 * S + 0.5) and got[1][0] == pytest.approx(0.95 * S - 0.5)
    for prefer in mouth.CORNER_CUES:                               # no line: the colour's ends
        got = mouth._corners(lips, None, ends, 0, 0, v, prefer)
        assert got[0][0] == pytest.approx(0.25 * S + 0.5)
    # a line too short for a mouth is not taken
    short = ((0.5 * S, v + 0.5), (0.6 * S, v + 0.5))
    assert mouth._corners(lips, short, ends, 0, 0, v, "line")[0][0] == pytest.approx(0.25 * S + 0.5)
    assert mouth._corners(np.zeros_like(lips), None, (-1, -1, 0.0, 0.0), 0, 0, v, "line") is None


@needs_data
def test_a_closed_mouths_lower_lip_is_not_taken_at_the_chins_crease():
    # franck pressing his pale lips: the lips' colour ran on into the chin's shading, and
    # its bottom was taken for the lower lip 0.16-0.23 eye distances low (CLOSED_LIP_MAX)
    from streamface.points import POINT_INDEX, POINT_NAMES
    from streamface.vision.extract import Extractor
    ref = D.reference_points(D.reference("franck"), POINT_NAMES)
    cap = cv2.VideoCapture(str(D.clip_path("franck")))
    wanted, i = (1014, 1244, 1543), 0
    for frame in wanted:
        while i < frame:
            assert cap.grab()
            i += 1
        ok, img = cap.read()
        i += 1
        assert ok
        fp = Extractor(smooth=False).process(img)
        eye = np.linalg.norm(ref[frame, POINT_INDEX["eye_l_outer"]] - ref[frame, POINT_INDEX["eye_r_outer"]])
        low = POINT_INDEX["lip_lower_outer"]
        assert fp.found and abs(fp.points[low, 1] - ref[frame, low, 1]) < 0.05 * eye, frame


def test_the_dark_band_walks_kernel_gives_the_numpy_ends():
    from streamface.vision.mouth import walk_dark_band, walk_dark_band_reference
    rng = np.random.default_rng(12)
    for k in range(300):
        g = rng.normal(150, rng.choice([3.0, 20.0]), (60, 90))
        row = rng.uniform(20, 40)
        for c in range(int(rng.integers(5, 30)), int(rng.integers(50, 88))):     # a dark line, a little wavy
            r = int(row + 3 * np.sin(c / rng.uniform(5, 20)))
            g[r - 1:r + 2, c] -= rng.uniform(10, 80)
        g = np.clip(g, 0, 255).astype(np.uint8)
        args = (g, rng.uniform(-5, 20), rng.uniform(40, 95), rng.uniform(30, 60), int(rng.integers(5, 25)),
                int(rng.integers(30, 58)), float(rng.choice([0.3, 0.5])), int(rng.integers(1, 4)),
                float(rng.choice([0.05, 0.02])), float(rng.choice([0.0, 0.6])), bool(rng.integers(2)),
                float(rng.choice([0.0, 0.1, 0.25])))
        got, want = walk_dark_band(*args), walk_dark_band_reference(*args)
        assert (got is None and want is None) or (got is not None and want is not None and
                                                  np.array_equal(np.array(got), np.array(want))), k


def test_the_kept_lip_components_are_the_numpy_ones():
    from streamface.vision import _finder_kernels as FK
    from streamface.vision import _track_kernels as TK
    from streamface.vision.mouth import kept_components_reference
    rng = np.random.default_rng(13)
    for _ in range(200):
        img = rng.integers(0, 256, (int(rng.integers(5, 40)), int(rng.integers(5, 70)))).astype(np.uint8)
        labels = np.empty(img.shape, np.int32)
        n, stats, cent = FK.label_dark(img, int(rng.integers(20, 120)), labels)
        if n == 0:
            continue
        k = int(rng.integers(1, n + 1))
        share, reach = float(rng.choice([0.15, 0.5])), float(rng.choice([16.0, 5.0]))
        got = TK.kept_components(labels, stats, cent, k, share, reach, np.empty(labels.shape, np.bool_))
        assert np.array_equal(got, kept_components_reference(labels, stats, cent, k, share, reach))


def _teeth_window(upper_red):
    """A mouth window (redness, gray), 40 rows: skin, an upper lip of redness `upper_red`
    (rows 8-15, dark), its shadowed edge (rows 14-15), teeth (16-22, bright, a* 137),
    the lower lip's shadowed edge (23-24, less red) and a red lower lip (25-32), skin."""
    red = np.r_[np.full(8, 132), np.full(8, upper_red), np.full(7, 137), 146, 146, np.full(8, 156), np.full(7, 133)]
    lum = np.r_[np.full(8, 120), np.full(6, 95), 80, 80, np.full(7, 160), 90, 90, np.full(8, 105), np.full(7, 120)]
    return column(red), column(lum)


def test_bright_teeth_under_a_pale_upper_lip_open_the_mouth():
    red, gray = _teeth_window(141)
    # the teeth are hardly less red than the pale upper lip: the redness reads closed lips
    assert MO._opening(*MO.midline_profiles(red, gray, 4), 19) is None
    # by their brightness: from the upper lip's shadowed edge to the lower lip's
    assert MO._teeth_opening(*MO.midline_profiles(red, gray, 4), 12, 28) == (14, 24)
    # a red upper lip: the same rows
    assert MO._teeth_opening(*MO.midline_profiles(*_teeth_window(156), 4), 12, 28) == (14, 24)


def test_no_teeth_opening_without_teeth():
    red, gray = _teeth_window(141)
    # a lower-lip highlight as red as the lip: no opening
    red_hi = red.copy()
    red_hi[16:23] = 156
    assert MO._teeth_opening(*MO.midline_profiles(red_hi, gray, 4), 12, 28) is None
    # closed lips: nothing 30 levels brighter than both lips
    flat = gray.copy()
    flat[16:23] = 110
    assert MO._teeth_opening(*MO.midline_profiles(red, flat, 4), 12, 28) is None


def _teeth_together(teeth_red):
    """franck laughing with his teeth together (2812): an upper lip (a* 155, rows 4-11),
    its shadowed edge (12), teeth of redness `teeth_red` about as bright as the lips
    (13-18), the dark line below them (19-20), a red, lit lower lip (21-30), skin."""
    red = np.r_[np.full(4, 140), np.full(8, 155), 154, np.full(6, teeth_red), 156, 158, np.full(10, 162),
                np.full(5, 142)]
    lum = np.r_[np.full(4, 150), np.full(8, 130), 88, np.full(6, 140), 80, 95, np.full(10, 145), np.full(5, 150)]
    return column(red), column(lum)


def test_teeth_together_between_two_dark_lines_open_the_mouth():
    red, gray = _teeth_together(149)
    # 6 a* levels paler than the upper lip: under the redness's 8, and no brighter than the lips
    assert MO._opening(*MO.midline_profiles(red, gray, 4), 19) is None
    assert MO._teeth_opening(*MO.midline_profiles(red, gray, 4), 10, 24) is None
    # from the upper lip's shadowed edge to past the line under the teeth
    assert MO._teeth_between_lines(*MO.midline_profiles(red, gray, 4), 19) == (12, 21)
    assert MO._teeth_between_lines(*MO.midline_profiles(red, gray, 4), 12) == (12, 21)      # found from either line


def test_one_dark_line_between_red_lips_is_no_teeth():
    # the rows between the lines as red as the lips: an upper lip between its edges, not teeth
    red, gray = _teeth_together(155)
    assert MO._teeth_between_lines(*MO.midline_profiles(red, gray, 4), 19) is None
    # a closed mouth: one dark line, the lips around it no brighter than it by 30
    red, gray = _teeth_together(149)
    flat = gray.copy()
    flat[12:19] = 100
    assert MO._teeth_between_lines(*MO.midline_profiles(red, flat, 4), 19) is None


def test_the_colours_corners_take_the_lines_height():
    # the lips' colour (window at patch row 100) is the redder lower lip (window rows
    # 10-22, mean row 16: patch 116.5) with the upper lip only at the midline, wider
    # than the line between the lips by more than 0.7: the colour gives the corners;
    # with on_line, at the height of a line's end within 0.1 eye distances of them,
    # unless the line is tilted or the colour comes first
    from streamface.vision.mouth import _corners
    lips = np.zeros((30, 80), bool)
    lips[10:23, 20:61] = True
    lips[5:9, 35:46] = True
    ends = (20, 60, 16.0, 16.0)
    line = ((77.5, 112.5), (103.5, 112.0))
    plain = _corners(lips, line, ends, 100, 50, 112.0, "line")
    assert plain[:2] == ((70.5, 116.5), (110.5, 116.5))
    assert _corners(lips, line, ends, 100, 50, 112.0, "line", on_line=True)[:2] == ((70.5, 112.5), (110.5, 112.0))
    short = ((86.5, 112.5), (103.5, 112.0))             # its left end 16 columns inside the colour's
    assert _corners(lips, short, ends, 100, 50, 112.0, "line", on_line=True)[:2] == ((70.5, 116.5), (110.5, 112.0))
    tilted = ((77.5, 108.0), (103.5, 117.0))
    assert _corners(lips, tilted, ends, 100, 50, 112.0, "line", on_line=True)[:2] == plain[:2]
    assert _corners(lips, line, ends, 100, 50, 112.0, "colour", on_line=True)[:2] == plain[:2]


def test_the_skin_rows_beyond_a_lip_are_the_rows_the_plain_scan_keeps():
    # `_rows_between`'s two runs against the scan over every row it replaced (the median reads no order)
    rng = np.random.default_rng(3)
    for _ in range(400):
        h = int(rng.integers(1, 70))
        red = rng.normal(150, 5, h).tolist()
        row = int(rng.integers(0, h))
        lip, lo, hi = int(rng.integers(0, h)), int(rng.integers(0, 15)), int(rng.integers(0, 25))
        for step in (+1, -1):
            rows = range(row, h) if step > 0 else range(row, -1, -1)
            bounds = (row, h - 1) if step > 0 else (0, row)
            scan = [red[r] for r in rows if lo <= abs(r - lip) < hi]
            assert sorted(mouth._rows_between(red, bounds, lip, lo, hi)) == sorted(scan)


def test_a_lip_edge_from_a_given_profile_is_the_one_it_computes():
    red = np.r_[np.full(5, 140), np.full(3, 158), np.full(6, 164), 161, 155, np.full(40, 154)]
    win = column(red)
    for step, row in ((+1, 5), (-1, 40)):
        assert mouth.lip_edge(win, 4, row, step, True, mouth.lip_profile(win, 4)) == mouth.lip_edge(win, 4, row, step, True)


def test_a_line_cut_at_a_shade_on_its_windows_edge_is_looked_for_about_its_own_row():
    # franck's pressed, arched lips: the arch's faint top has its darkest row on the
    # window's top row (the shade under the nose), LINE_INSIDE refuses those columns and
    # the line stops at the centre; a window about the line's own row finds it whole
    from streamface.vision.parts import MEAN_UV, PATCH_H, PATCH_W
    mean = MEAN_UV[mouth._MOUTH6]
    v_line = 0.5 * (mean[4, 1] + mean[5, 1])
    v0, v1 = int(v_line - 0.12 * S), int(v_line + 0.12 * S)
    gray = np.full((PATCH_H, PATCH_W), 170, np.uint8)
    u_r, u_l = int(mean[0, 0]), int(mean[1, 0])
    cc = int(0.5 * (u_r + u_l))
    row = int(v_line) + 3
    gray[row - 1:row + 2, u_r:u_l + 1] = 100                        # the line between the lips
    gray[row - 1:row + 2, cc - 4:cc + 8] = 140                      # faint at the arch's top
    gray[v0 - 3:v0 + 1, cc - 4:cc + 8] = 120                        # a shade on the window's top row
    first = mouth._dark_line(gray, mean, v0, v1, True)
    assert first is not None and not mouth._corners_ok(*first)       # cut short at the centre
    got = mouth._followed_line(gray, mean, first, True)
    assert mouth._corners_ok(*got)
    assert abs(got[0][0] - (u_r + 0.5)) <= 1 and abs(got[1][0] - (u_l + 0.5)) <= 1
    assert abs(got[0][1] - (row + 0.5)) <= 1 and abs(got[1][1] - (row + 0.5)) <= 1
    whole = mouth._dark_line(gray, mean, v0 + 6, v1, True)           # a line that makes a mouth stays
    assert mouth._followed_line(gray, mean, whole, True) is whole


def test_a_line_darker_at_its_centre_ends_by_its_darkness_near_each_corner():
    # cap12's closed mouth: the line darkest at the centre, a long faint stretch out to
    # one corner (0.45 of the centre's contrast); the side's share stops at that
    # stretch's inner end, the darkness near the end runs it out to the corner
    gray = np.full((40, 120), 200, np.uint8)
    gray[19:22, 30:90] = 155                     # the faint stretch (contrast 45)
    gray[19:22, 52:69] = 100                     # the dark centre (contrast 100)
    gray[19:22, 69:90] = 140                     # the other side (contrast 60)
    side = mouth.walk_dark_band(gray, 5, 115, 60, 10, 30, keep=0.3, end_share=0.6)
    near = mouth.walk_dark_band(gray, 5, 115, 60, 10, 30, keep=0.3, end_share=0.6, end_reach=0.25)
    assert side[0][0] == pytest.approx(51.5, abs=1)             # stopped at the stretch's inner end
    assert near[0][0] == pytest.approx(30.5, abs=1)             # out to the corner
    assert side[1][0] == pytest.approx(89.5, abs=1) and near[1][0] == pytest.approx(89.5, abs=1)


def test_the_extractors_local_line_end_finds_a_faint_corner_its_default_stops_short_of():
    # a mouth patch (the extractor's own measurement, its patch the image): the line between
    # the lips dark at the centre (grey 70) and faint (135) over 25 columns out to the right
    # corner, on skin (about 177) and lips as bright as the skin; the centre's darkness
    # stops the default's end 25 columns inside, the darkness near the end takes it out
    from streamface.points import POINT_INDEX
    from streamface.vision.extract import Extractor
    from streamface.vision.parts import MEAN_UV, PATCH_H, PATCH_W, U0, V0
    from streamface.vision.shape import Similarity
    mean = MEAN_UV[mouth._MOUTH6]
    row = int(round(0.5 * (mean[4, 1] + mean[5, 1])))
    right, left = int(mean[0, 0]) - 12, int(mean[1, 0]) + 4        # the corners' columns
    cc = int(0.5 * (mean[0, 0] + mean[1, 0]))
    bgr = np.empty((PATCH_H, PATCH_W, 3), np.uint8)
    bgr[:] = (150, 170, 200)                                          # skin
    bgr[row - 7:row + 8, cc - 12:cc + 13] = (140, 150, 230)           # the lips' colour at the centre
    bgr[row - 1:row + 2, right:left + 1] = (135, 135, 135)            # the faint line, corner to corner
    bgr[row - 1:row + 2, cc - 10:cc + 11] = (70, 70, 70)              # dark at the centre
    bgr[row - 1:row + 2, cc + 11:left + 1] = (115, 115, 115)          # less faint on the other side
    identity = Similarity(S, 0.0, U0, V0)                             # patch pixels = image pixels
    corner = {}
    for on in (False, True):
        # (the closed mouth's seam walk off: it takes the faint line out too, mouth_corners.CLOSED_VALLEY_DEPTH)
        pts, _, _ = Extractor(smooth=False, line_local_end=on, closed_valley=None)._measure(bgr, identity,
                                                                                         tracking=False)
        corner[on] = pts[POINT_INDEX["mouth_r_corner"]]
        assert abs(pts[POINT_INDEX["mouth_l_corner"], 0] - (left + 0.5)) <= 1.5       # the other side either way
    assert abs(corner[True][0] - (right + 0.5)) <= 1.5 and abs(corner[True][1] - (row + 0.5)) <= 1
    assert corner[False][0] > right + 20                              # the default: at the dark centre's end
