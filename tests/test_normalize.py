import pytest

from services.translator.normalize import CoordinateError, normalize


def norm(text):
    n = normalize(text)
    return n.text, n.numbers, n.coords


def resolved(n) -> str:
    """The normalised text with each word slot put back."""
    return " ".join(n.slots[int(w[2:-1])] if w.startswith("<w") else w for w in n.words)


@pytest.mark.parametrize("text, coord", [
    ("38.7969 N, 75.1538 W", (38.7969, -75.1538)),
    ("38.7969° N, 75.1538° W", (38.7969, -75.1538)),
    ("38.7969N 75.1538W", (38.7969, -75.1538)),
    ("N 38.7969, W 75.1538", (38.7969, -75.1538)),
    ("27.47 S, 153.03 E", (-27.47, 153.03)),
    ("N 38° 47.814', W 75° 09.228'", (38.7969, -75.1538)),
    ("38°47'48.84\"N 75°09'13.68\"W", (38.7969, -75.1538)),
    ("latitude 38.7969, longitude -75.1538", (38.7969, -75.1538)),
    ("lat 38.7969 lon -75.1538", (38.7969, -75.1538)),
    ("start at 38.7969, -75.1538", (38.7969, -75.1538)),
    ("start at (38.7969, -75.1538).", (38.7969, -75.1538)),
    ("start at 38.7969 -75.1538", (38.7969, -75.1538)),
    ("38.7969 N latitude, 75.1538 W longitude", (38.7969, -75.1538)),
    ("lat: 38.7969, lon: -75.1538", (38.7969, -75.1538)),
    ("N38.7969 W75.1538", (38.7969, -75.1538)),
    ("38 47.814 N 75 09.228 W", (38.7969, -75.1538)),
    ("N38 47.814 W075 09.228", (38.7969, -75.1538)),
    ("starts at latitude and longitude 38.7969, -75.1538", (38.7969, -75.1538)),
    ("start at minus thirty eight point seven nine six nine latitude seventy five point one five three eight longitude",
     (-38.7969, 75.1538)),
    ("okay last one before coffee start minus thirty eight point seven nine minus seventy five point one", (-38.79, -75.1)),
    ("latitude 38.7969 N, longitude 75.1538 W", (38.7969, -75.1538)),
    ("thirty eight point seven nine six nine north seventy five point one five three eight west", (38.7969, -75.1538)),
    ("latitude thirty eight point seven nine six nine longitude minus seventy five point one five three eight",
     (38.7969, -75.1538)),
    ("thirty eight degrees forty seven point eight one four minutes north seventy five degrees nine point two two "
     "eight minutes west", (38.7969, -75.1538)),
])
def test_coordinate_formats(text, coord):
    _, _, coords = norm(f"start at {text} then move east 10 m")
    assert len(coords) == 1
    assert coords[0] == pytest.approx(coord, abs=1e-6)


def test_coordinates_become_placeholders_and_numbers_too():
    text, numbers, coords = norm("Start at 38.7969 N, 75.1538 W. Move south 30 m. End at 38.7968 N, 75.1535 W.")
    assert text == "start at <p0> move <w0> <n0> m end at <p1>"
    assert numbers == [30.0] and coords == [(38.7969, -75.1538), (38.7968, -75.1535)]


@pytest.mark.parametrize("phrase, value, unit", [
    ("500 feet", 152.4, "m"), ("30 ft", 9.144, "m"), ("100 yards", 91.44, "m"), ("1.5 km", 1500, "m"),
    ("2 nautical miles", 3704, "m"), ("0.5 nmi", 926, "m"), ("3 knots", 1.543332, "mps"), ("2 kn", 1.028888, "mps"),
    ("1.5 m/s", 1.5, "mps"), ("one point five meters per second", 1.5, "mps"), ("10 metres", 10, "m"),
    ("10m", 10, "m"), ("60 degrees", 60, "deg"), ("135°", 135, "deg"), ("7.2 km/h", 2, "mps"),
])
def test_units_to_si(phrase, value, unit):
    text, numbers, _ = norm(f"go {phrase} now")
    assert numbers == [pytest.approx(value, abs=1e-6)]
    assert text == f"go <n0> {unit} now"


@pytest.mark.parametrize("spoken, value", [
    ("one hundred and twenty", 120), ("one hundred twenty", 120), ("two hundred fifty", 250),
    ("zero point five", 0.5), ("thirty five", 35), ("one thousand two hundred", 1200),
    ("heading zero four five", 45), ("two and a half knots", 2.5 * 0.514444), ("half a knot", 0.257222), ("heading one eight zero", 180), ("minus ten", -10), ("at point five", 0.5),
])
def test_spoken_numbers(spoken, value):
    _, numbers, _ = norm(spoken)
    assert numbers == [value]


@pytest.mark.parametrize("text, words", [
    ("circle once", "circle <n0> times"), ("circle twice", "circle <n0> times"), ("orbit x3", "orbit <n0> times"),
    ("counter clockwise", "ccw"), ("counter-clockwise", "ccw"), ("anticlockwise", "ccw"), ("clockwise", "cw"),
    ("move SE", "move southeast"), ("south west", "southwest"), ("north-northeast", "nne"), ("NNW", "nnw"),
    ("head northward", "head north"), ("east south east", "ese"),
])
def test_words_are_canonical(text, words):
    assert resolved(normalize(text)) == words


@pytest.mark.parametrize("text, words, numbers, units", [
    # shorthand: a bare number after "@" is a speed in m/s; one with a unit keeps it
    ("hdg 160 300m @0.8 / dpt 5", "heading <n0> <n1> m at <n2> mps depth <n3>", [160, 300, 0.8, 5], ["", "m", "mps", ""]),
    ("@2kts", "at <n0> mps", [1.028888], ["mps"]),
    # glued labels: d20 is a depth, 1t is turns; an ordinal is no start ("on 1st")
    ("SW 500m d20 | circ 1t r20", "southwest <n0> m depth <n1> circle <n2> turns radius <n3>", [500, 20, 1, 20],
     ["m", "", "", ""]),
    ("dpt20 on 1st", "depth <n0> on first", [20], [""]),
    # "once at 20 m" counts; "once at the buoy" does not; "a long one" is no number
    ("once at 20 m, once at the buoy", "<n0> times at <n1> m once at the buoy", [1, 20], ["", "m"]),
    ("it's a long one.", "its a long thing", [], []),
    ("at 1.2 m/s the whole way", "at <n0> mps throughout", [1.2], ["mps"]),
    # "right next to" is an intensifier; "to the right over 100 m" is a side
    ("end right next to the boat", "end next to the boat", [], []),
    ("to the right over 100 m", "to the right over <n0> m", [100], ["m"]),
    # more abbreviations; "a turn each" counts; "twice as wide" doubles, it is no count of turns
    ("boustro L sp50m | cir 1x r20", "boustrophedon left spacing <n0> m circle <n1> times radius <n2>", [50, 1, 20],
     ["m", "", ""]),
    ("a turn each", "<n0> turn each", [1], [""]),
    ("repeat the ring twice as wide", "repeat the ring doubled", [], []),
    # a number that names a thing, a time or a year is no value
    ("cable IA-07, target T-112, WTG B04, the J4 sub, pile D09", "cable tag target tag wtg tag the tag sub pile tag",
     [], []),
    ("launch at 23:30, back before the 0300 hrs crew change", "launch at time back before the time crew change", [],
     []),
    ("she went down in 1791; the 1960s plans", "she went down in the plans", [], []),
    ("Sector 2\ndesc 60ft", "descend to <n0> m", [18.288], ["m"]),
    ("brg 090 -> 162 -> 234", "bearing <n0> <n1> <n2>", [90, 162, 234], ["", "", ""]),
    # spoken: a bearing said digit by digit, then a distance; "once she's wet"; "every one"
    ("go two seven zero one fifty meters", "go <n0> <n1> m", [270, 150], ["", "m"]),
    # a sign glued to a shorthand label stays a sign (a negative radius is then refused, not made positive)
    ("orb x2 r-15 cw", "orbit <n0> times radius <n1> cw", [2, -15], ["", ""]),
    ("circles r=15, 30 m", "circles radius <n0> <n1> m", [15, 30], ["", "m"]),
    ("NE100 / SW50m", "northeast <n0> southwest <n1> m", [100, 50], ["", "m"]),
    # shorthand of set M
    ("hdg340 230m @2.2ms / b160 / 185T 190m / v=1.2m/s", "heading <n0> <n1> m at <n2> mps bearing <n3> bearing <n4> "
     "<n5> m speed <n6> mps", [340, 230, 2.2, 160, 185, 190, 1.2], ["", "m", "mps", "", "", "m", "mps"]),
    ("mow R 15m spc 60m ext | trk R sp40m w80m", "mow right spacing <n0> m extent <n1> m track right spacing <n2> m "
     "extent <n3> m", [15, 60, 40, 80], ["m", "m", "m", "m"]),
    ("Surface and recover at 38.7968 N, 75.1535 W", "recover at <p0>", [], []),
    # a compass word or "Port" inside a name is neither a leg nor a side; "Go North East" is a leg
    ("the Osaka South Port transponder, the Durban North Pier; Go North East 100 m",
     "the osaka harbour transponder the durban pier go northeast <n0> m", [100], ["m"]),
    ("a wreck in about 14 m of water; the Grade 11s; SP x8 r80", "a wreck in about water the grade spiral <n0> times "
     "radius <n1>", [8, 80], ["", ""]),
    # a comparison whose value is said beside it is no count of turns
    ("twice as far as the morning leg, so 500 m", "scaled as the morning leg so <n0> m", [500], ["m"]),
    # labels and pronouns: "the circle from step two", "isn't one of our sites", "one more time"
    ("the circle from step two, one more time; not one of our sites", "the circle from step tag again not thing of our "
     "sites", [], []),
    ("head zero nine zero three hundred meters", "head <n0> <n1> m", [90, 300], ["", "m"]),
    ("once she's wet", "once shes wet", [], []),
    ("Once that's wrapped up, once there's slack", "once thats wrapped up once theres slack", [], []),
    # spoken: three bearings said digit by digit in one breath after "courses"; "decimal" for the point
    ("on headings one two zero two four zero", "on headings <n0> <n1>", [120, 240], ["", ""]),
    ("depth four decimal five meters", "depth <n0> m", [4.5], ["m"]),
    ("rings one inside the other, one by one", "rings thing inside the other", [], []),
    ("trincomalee is the long one start at", "trincomalee is the long thing start at", [], []),
    ("every one counter-clockwise", "every thing ccw", [], []),
    ("diameters of 30, 60 and 90 m, 6 m deep", "radii <n0> m <n1> m and <n2> m <n3> m deep", [15, 30, 45, 6],
     ["m", "m", "m", "m"]),
    # a config line's cells and a phone note's symbols (set P)
    ("move=hdg:330,dist:250m,s:1.5kts", "move heading <n0> dist <n1> m speed <n2> mps", [330, 250, 0.771666],
     ["", "m", "mps"]),
    ("circle=cw,r=20m,n=2; N=400m; mv brg=180 d=40m", "circle cw radius <n0> m <n1> times north <n2> m move bearing "
     "<n3> distance <n4> m", [20, 2, 400, 180, 40], ["m", "", "m", "", "m"]),
    ("↓30ft → spiral ccw ×4 r40m ≈3m over bottom", "descend to <n0> m spiral ccw <n1> times radius <n2> m about <n3> m "
     "above the bottom", [9.144, 4, 40, 3], ["m", "", "m", "m"]),
    ("orbit ccw Ø40m ×1", "orbit ccw radius <n0> m <n1> times", [20, 1], ["m", ""]),
    ("250° 0,5nm @1,5m/s", "<n0> deg <n1> m at <n2> mps", [250, 926, 1.5], ["deg", "m", "mps"]),
    ("legs=[045:300m, 165:300m]", "legs bearing <n0> <n1> m bearing <n2> <n3> m", [45, 300, 165, 300], ["", "m", "", "m"]),
    ("st N68°12.000 E14°33.000 / hdg 090,250m", "start at <p0> heading <n0> <n1> m", [90, 250], ["", "m"]),
    # a range said by its ends and its step is the list it stands for; an uneven one stays as said
    ("radii from 10 m up to 50 m in 10 m steps", "radii <n0> m <n1> m <n2> m <n3> m and <n4> m", [10, 20, 30, 40, 50],
     ["m"] * 5),
    ("from 10 m to 35 m in 10 m steps", "from <n0> m to <n1> m in <n2> m steps", [10, 35, 10], ["m"] * 3),
    ("over the reported sinking position", "over the reported position", [], []),
    ("N300m E300m; S 33.85 E 151.2", "north <n0> m east <n1> m <p0>", [300, 300], ["m", "m"]),
    ("spiral ccw ×4 r40m ≈3m over bottom; radii of 12, 24 and 36 m, one each; the low on the 21st",
     "spiral ccw <n0> times radius <n1> m about <n2> m above the bottom radii of <n3> m <n4> m and <n5> m <n6> times "
     "each the low on the", [4, 40, 3, 12, 24, 36, 1], ["", "m", "m", "m", "m", "m", ""]),
    # signed decimals with degree signs; a time before a colon; "after that" points at nothing
    ("Start at -41.2750°, 174.7850°. Head 135° for 260 m", "start at <p0> head <n0> deg for <n1> m", [135, 260],
     ["deg", "m"]),
    ("the turning basin, 14:20: a reefer went over; after that spiral out", "the turning basin time a reefer went over "
     "then spiral out", [], []),
    # "down the corridor" is a way, not a depth; "a nautical mile on 090°" a distance, "about a nautical
    # mile long" the story's
    ("head due west 400 m down the proposed corridor", "head due west <n0> m along the proposed corridor", [400],
     ["m"]),
    ("then a nautical mile on 090°; it is about a nautical mile long", "then <n0> m on <n1> deg it is about a nautical "
     "mile long", [1852, 90], ["m", "deg"]),
    # no latitude is 100: "north a hundred east a hundred" are legs
    ("then north a hundred east a hundred south a hundred", "then north <n0> east <n1> south <n2>", [100, 100, 100],
     ["", "", ""]),
    # … but a colon with a space after it is a title's, and a comma before three digits a separator
    ("Triangle at 1.5 m/s: bearing 030 for 1,500 m", "triangle at <n0> mps bearing <n1> for <n2> m", [1.5, 30, 1500],
     ["mps", "", "m"]),
])
def test_shorthand_and_narrative_forms(text, words, numbers, units):
    n = normalize(text)
    assert (resolved(n), n.numbers, n.units) == (words, numbers, units)


def test_direction_words_become_slots_in_reading_order():
    n = normalize("track left 100 m, move south 30 m, circle counter clockwise and go NE 5 m")
    assert n.text == "track <w0> <n0> m move <w1> <n1> m circle <w2> and go <w3> <n2> m"
    assert n.slots == ["left", "south", "ccw", "northeast"]


@pytest.mark.parametrize("text, slots", [
    ("move north east south and west 50 m each", ["north", "east", "south", "west"]),
    ("move north east, south west and north 50 m each", ["north", "east", "south", "west", "north"]),
    ("go north east 50 m then south west 20 m", ["northeast", "southwest"]),
    ("travel 410 ft west, northwest 410 ft", ["west", "northwest"]),  # a comma parts two legs
    ("head west northwest 50 m", ["wnw"]),
])
def test_a_list_of_compass_points_is_not_read_as_intercardinals(text, slots):
    assert normalize(text).slots == slots


def test_m_then_s_is_a_distance_south_not_a_speed():
    n = normalize("then go 1340 m S at 80 m depth")
    assert (n.text, n.numbers, n.slots) == ("then go <n0> m <w0> at <n1> m depth", [1340, 80], ["south"])


def test_two_plain_values_are_not_coordinates():
    assert norm("circle at 10 20 m")[2] == [] and norm("go to 10, 20")[2] == []


def test_radius_lists_are_not_coordinates():
    text, numbers, coords = norm("circle cw at radii of 27.8, 55.6 and 83.4 m")
    assert coords == [] and numbers == [27.8, 55.6, 83.4]


def test_spoken_lists_are_not_merged():
    _, numbers, _ = norm("circles of twenty forty and one hundred metres")
    assert numbers == [20, 40, 100]


def test_bad_minutes_are_refused():
    with pytest.raises(CoordinateError, match="minutes"):
        normalize("start at N 38° 67.5', W 75° 09.2'")


def test_garbage_is_harmless():
    n = normalize("@@@@ [[[ Tr: Sp: ]]] 42")
    assert n.coords == [] and n.numbers == [42]
    assert normalize("").words == []


def test_positions_are_numbered_in_reading_order_whatever_their_format():
    n = normalize("start at 38.79 N, 75.15 W then go east 5 m and end at latitude 38.8, longitude -75.1")
    assert n.text == "start at <p0> then go <w0> <n0> m and end at <p1>"
    assert n.coords == [(38.79, -75.15), (38.8, -75.1)]


def test_contractions_do_not_leave_stray_letters():
    assert normalize("let's go, that's all, I'd like it").words == ["lets", "go", "thats", "all", "id", "like", "it"]


def test_a_spaced_slash_between_numbers_ends_a_command_and_a_glued_one_lists():
    spaced, glued = normalize("alt4 / 135 250m"), normalize("r25/50/75")
    assert spaced.breaks[spaced.words.index("<n1>")] == ";"
    assert [glued.breaks[glued.words.index(w)] for w in ("<n1>", "<n2>")] == [",", ","]


@pytest.mark.parametrize("text, slots", [
    ("end right back at the start", []),
    ("orbit right over the wreck, then right where it ends spiral out", []),
    ("all right, run the lines", []),
    ("run survey lines to the right there", ["right"]),
    ("lawnmower right, 20 m spacing", ["right"]),
    ("track right over 100 m", ["right"]),
])
def test_right_as_just_is_not_a_side(text, slots):
    assert normalize(text).slots == slots
