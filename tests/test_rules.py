"""The rule reader, class by class (the classes the independent sets showed), and that no text,
however odd, makes it fail in any way but a clear refusal."""

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from services.translator import rules
from services.translator.errors import TranslationError
from services.translator.normalize import CoordinateError, normalize
from shared.language import print_mission

S, E = "[S: 38.7969, -75.1538]", "[E: 38.7968, -75.1535]"
START, END = "start at 38.7969 N, 75.1538 W.", "End at 38.7968 N, 75.1535 W."


def read(text: str) -> str:
    return print_mission(rules.read(normalize(text)).mission)


@pytest.mark.parametrize("text, middle", [
    # shorthand: labels, glued units, separators, and S/E command letters before a position
    ("S 38.7969N 75.1538W / dpt 8 / hdg 300 900ft @2.5kts / LM R sp20 ext120 / E 38.7968N 75.1535W",
     "[Az: d, 8] [Mv: 300, 274.32, 1.28611, n, n] [Tr: right, 20, 120, n, n]"),
    ("st 38.7969N 75.1538W | 000 60m | 072 60m | fin 38.7968N 75.1535W",
     "[Mv: 0, 60, 1, n, n] [Mv: 72, 60, 1, n, n]"),
    ("st 38.7969N 75.1538W; orb x2 r15 ccw alt 2; fin 38.7968N 75.1535W", "[Cr: 2, 15, ccw, a, 2]"),
    # a depth said on its own line is a depth change, not the previous command's
    ("st 38.7969N 75.1538W ; crs 070 600m ; dep 3m ; circ 1x r30 ccw ; fin 38.7968N 75.1535W",
     "[Mv: 70, 600, 1, n, n] [Az: d, 3] [Cr: 1, 30, ccw, n, n]"),
    # numbered steps: their numbers are not values
    (f"Step 1: {START}\n2) Dive to 6 m\n3. Head east 200 m\n4 - {END}", "[Az: d, 6] [Mv: 90, 200, 1, n, n]"),
    # a distance said before its compass point starts the next leg
    (f"{START} Travel SE 60 metres, 60 metres SW then north-west 60 metres. {END}",
     "[Mv: 135, 60, 1, n, n] [Mv: 225, 60, 1, n, n] [Mv: 315, 60, 1, n, n]"),
    # a shape said before its legs gives them its speed and depth
    (f"{START} Diamond at 2 m/s, 20 m deep: NE 250 m, SE 250 m. {END}",
     "[Mv: 45, 250, 2, d, 20] [Mv: 135, 250, 2, n, n]"),
    (f"{START} Hexagon with 100 m sides on headings 0, 60 and 120. {END}",
     "[Mv: 0, 100, 1, n, n] [Mv: 60, 100, 1, n, n] [Mv: 120, 100, 1, n, n]"),
    # lists and distributive words
    (f"{START} Make three clockwise circles, one turn each, radii 10, 20 and 30 ft. {END}",
     "[Cr: 1, 3.048, cw, n, n] [Cr: 1, 6.096, cw, n, n] [Cr: 1, 9.144, cw, n, n]"),
    (f"{START} Three concentric circles, clockwise, 1 turn each, diameters 20 m, 40 m and 60 m. {END}",
     "[Cr: 1, 10, cw, n, n] [Cr: 1, 20, cw, n, n] [Cr: 1, 30, cw, n, n]"),
    (f"{START} Orbit counter-clockwise twice at 15 m radius and twice at 30 m radius. {END}",
     "[Cr: 2, 15, ccw, n, n] [Cr: 2, 30, ccw, n, n]"),
    # attributes said before the verb belong to the leg they are said with
    (f"{START} At 2 m/s, go east 200 m, then, 4 m off the bottom, go north 80 m. {END}",
     "[Mv: 90, 200, 2, n, n] [Mv: 0, 80, 1, a, 4]"),
    # a role word touching one number is that number's
    (f"{START} Go north 100 m, then survey lines to the right 20 meters apart for a hundred meters. {END}",
     "[Mv: 0, 100, 1, n, n] [Tr: right, 20, 100, n, n]"),
    # spoken forms: hundreds said as two numbers, "oh" for zero, "once" as a conjunction
    ("start at thirty eight point seven nine six nine north seventy five point one five three eight west "
     "head two oh five for one twenty meters and once it is there circle once clockwise at ten meters radius "
     "end at thirty eight point seven nine six eight north seventy five point one five three five west",
     "[Mv: 205, 120, 1, n, n] [Cr: 1, 10, cw, n, n]"),
    (f"{START} Spiral out clockwise, 3 turns to a 30 m radius, then move north 120 m and do the same spiral "
     f"again. {END}", "[Sp: 3, 30, cw, n, n] [Mv: 0, 120, 1, n, n] [Sp: 3, 30, cw, n, n]"),
    # a turn direction said with a leg belongs to the circle or spiral that follows
    (f"{START} Go north 150 m and finish with a counter-clockwise spiral, 3 turns out to 30 m. {END}",
     "[Mv: 0, 150, 1, n, n] [Sp: 3, 30, ccw, n, n]"),
    # "the lines" refers back to the survey; it is not another one
    (f"{START} Go south 200 m, run a lawnmower to the right, lines 20 m apart over 100 m. After the lines, "
     f"come down to 3 m above the seabed. {END}",
     "[Mv: 180, 200, 1, n, n] [Tr: right, 20, 100, n, n] [Az: a, 3]"),
    # shorthand labels after their numbers, and abbreviations for start, end and altitude
    ("LCH 38.7969N 75.1538W // hd S 30m // mow L 14ls 100ext 2mab // REC 38.7968N 75.1535W",
     "[Mv: 180, 30, 1, n, n] [Tr: left, 14, 100, a, 2]"),
    # a depth said for "all legs" applies from the first of them
    ("1) start 38.7969N 75.1538W\n2) triangle, 200 m legs: bearings 000, 120, 240; all legs 6 m above the bottom\n"
     "3) end 38.7968N 75.1535W", "[Mv: 0, 200, 1, a, 6] [Mv: 120, 200, 1, n, n] [Mv: 240, 200, 1, n, n]"),
    # letter markers are not compass points
    ("a. start 38.7969N 75.1538W\nb. go E 300 m\ne. go S 120 m\nf. finish 38.7968N 75.1535W",
     "[Mv: 90, 300, 1, n, n] [Mv: 180, 120, 1, n, n]"),
    # "do the same there" repeats the pattern flown at the last place, not the leg that led on
    (f"{START} Go east 350 m and circle twice counter-clockwise with a 25 m radius, then go south-east 400 m "
     f"and do the same there. {END}",
     "[Mv: 90, 350, 1, n, n] [Cr: 2, 25, ccw, n, n] [Mv: 135, 400, 1, n, n] [Cr: 2, 25, ccw, n, n]"),
    # "close the loop" heads no circle
    (f"{START} Go north 200 m, then east 100 m, and close the loop by heading south 200 m. {END}",
     "[Mv: 0, 200, 1, n, n] [Mv: 90, 100, 1, n, n] [Mv: 180, 200, 1, n, n]"),
    # "once at 20 m" is a count; "once the … is done" is not
    (f"{START} Loop three times at 8 m radius anticlockwise, then once at 16 m, same direction. Once the "
     f"last loop is done, head west 90 m. {END}",
     "[Cr: 3, 8, ccw, n, n] [Cr: 1, 16, ccw, n, n] [Mv: 270, 90, 1, n, n]"),
    # legs given as "<distance> on <bearing>": the word "bearing" names the number after it
    (f"{START} Box it in: 80 m on bearing 045, 40 m on 135, 80 m on 225. {END}",
     "[Mv: 45, 80, 1, n, n] [Mv: 135, 40, 1, n, n] [Mv: 225, 80, 1, n, n]"),
    # a speed for "the whole way" is every leg's; "both legs" are the two said with it
    (f"{START} Go north 50 m, east 60 m, then south 70 m, at 1.4 m/s the whole way. {END}",
     "[Mv: 0, 50, 1.4, n, n] [Mv: 90, 60, 1.4, n, n] [Mv: 180, 70, 1.4, n, n]"),
    # "the last ring", "every ring", "after the lawnmower" name commands said already
    (f"{START} Fly two concentric rings of 10 and 20 m radius, both clockwise, one lap each, at 4 m depth on "
     f"every ring. After the last ring, go south 40 m. {END}",
     "[Cr: 1, 10, cw, d, 4] [Cr: 1, 20, cw, d, 4] [Mv: 180, 40, 1, n, n]"),
    # a distance that says where a place is belongs to no command; "a long one" is no number
    (f"It's a long one. {START}, which is about 250 m north of the buoy. Run east 120 m, then sink to "
     f"18 m. {END}", "[Mv: 90, 120, 1, n, n] [Az: d, 18]"),
    # shorthand speeds after "@", glued depth letters and turn counts
    ("st 38.7969N 75.1538W | NE 300m @1.3 d15 | circ 1t r20 cw | fin 38.7968N 75.1535W",
     "[Mv: 45, 300, 1.3, d, 15] [Cr: 1, 20, cw, n, n]"),
    # a depth change said while the next leg runs is that leg's depth; surfacing is a depth of 0 m
    (f"{START} Descending to 12 m on the way, it heads west 200 m. Then bring it up to the surface. {END}",
     "[Mv: 270, 200, 1, d, 12] [Az: d, 0]"),
    (f"{START} Sink to 6 m while heading south 90 m. {END}", "[Mv: 180, 90, 1, d, 6]"),
    # "hold/keep it … off the bottom" before a leg is a command of its own
    (f"{START} Keep it 3 m off the bottom, then drive north 70 m. {END}", "[Az: a, 3] [Mv: 0, 70, 1, n, n]"),
    # … but joined to the leg by "and" it is the leg's
    (f"{START} Keep 3 m off the bottom and head east for 70 m. {END}", "[Mv: 90, 70, 1, a, 3]"),
    # circles said by their turns alone, one after another; "repeat … 5 m shallower" and "once more"
    (f"{START} Go east 100 m at 20 m depth, then one lap at a 10 m radius anticlockwise, one at 20 m and one at "
     f"30 m. Repeat that circle 5 m shallower. {END}",
     "[Mv: 90, 100, 1, d, 20] [Cr: 1, 10, ccw, n, n] [Cr: 1, 20, ccw, n, n] [Cr: 1, 30, ccw, n, n] "
     "[Cr: 1, 30, ccw, d, 15]"),
    # a bearing said before the verb is its leg's; "the same orbit" repeats; "at the same speed"
    (f"{START} On course 200, 5 m above the seabed, it runs 400 m at 1.4 m/s, then circles once clockwise at "
     f"15 m radius. Then east 80 m at the same speed and the same orbit. {END}",
     "[Mv: 200, 400, 1.4, a, 5] [Cr: 1, 15, cw, n, n] [Mv: 90, 80, 1.4, n, n] [Cr: 1, 15, cw, n, n]"),
    # a count said before the head noun is not its turns: "all three loops …, two laps each"
    (f"{START} Then all three loops clockwise, two laps each, with radii of 5, 10 and 15 m. {END}",
     "[Cr: 2, 5, cw, n, n] [Cr: 2, 10, cw, n, n] [Cr: 2, 15, cw, n, n]"),
    # a list said with "then": "headings 30 then 90 then 150", "at 10 m radius then 20 then 30"
    ("start at thirty eight point seven nine six nine north seventy five point one five three eight west square "
     "fifty meters each side headings ten then one hundred then one ninety end at thirty eight point seven nine "
     "six eight north seventy five point one five three five west",
     "[Mv: 10, 50, 1, n, n] [Mv: 100, 50, 1, n, n] [Mv: 190, 50, 1, n, n]"),
    (f"{START} Then two circles clockwise, one turn each, at 10 m radius then 20. {END}",
     "[Cr: 1, 10, cw, n, n] [Cr: 1, 20, cw, n, n]"),
    # "the same again: another …" says what it repeats; "again at 2 m/s" after a leg is that leg's speed
    (f"{START} Go 100 m on bearing 045 and spiral out clockwise, two turns, to 20 m. Then the same again: "
     f"another 100 m on 045 and the same spiral. Back on bearing 225 the same 200 m, again at 1.5 m/s. {END}",
     "[Mv: 45, 100, 1, n, n] [Sp: 2, 20, cw, n, n] [Mv: 45, 100, 1, n, n] [Sp: 2, 20, cw, n, n] "
     "[Mv: 225, 200, 1.5, n, n]"),
    # a number in a name said before the start is no value ("Hornsea 3", "Formosa 1, off Miaoli")
    (f"Hornsea 3 array, cable 2: {START} Go north 300 m at 10 m depth. {END}", "[Mv: 0, 300, 1, d, 10]"),
    (f"Formosa 1 off Miaoli. {START} Go north 300 m. {END}", "[Mv: 0, 300, 1, n, n]"),
    # "spacing 10 m total extent 60 m": a cue word before another cue goes with the next number
    (f"{START} Boustrophedon to the right: line spacing 10 m total extent 60 m. {END}",
     "[Tr: right, 10, 60, n, n]"),
    # a repeat says what it repeats and what it changes
    (f"{START} It goes southwest 120 m and does a lawnmower to the left, 12 m line spacing, 60 m extent. "
     f"After that it heads northwest 120 m and does the same pattern again. {END}",
     "[Mv: 225, 120, 1, n, n] [Tr: left, 12, 60, n, n] [Mv: 315, 120, 1, n, n] [Tr: left, 12, 60, n, n]"),
    (f"{START} Mow the lawn to the left with 10 m spacing over 50 m. Then it goes south 60 m and does the same "
     f"survey again, but to the right this time. {END}",
     "[Tr: left, 10, 50, n, n] [Mv: 180, 60, 1, n, n] [Tr: right, 10, 50, n, n]"),
    (f"{START} At 20 m depth, run a 150 m box: east, south, west and north, in that order. Then the same box "
     f"again, 5 m deeper. {END}",
     "[Mv: 90, 150, 1, d, 20] [Mv: 180, 150, 1, n, n] [Mv: 270, 150, 1, n, n] [Mv: 0, 150, 1, n, n] "
     "[Mv: 90, 150, 1, d, 25] [Mv: 180, 150, 1, n, n] [Mv: 270, 150, 1, n, n] [Mv: 0, 150, 1, n, n]"),
    (f"{START} Loiter clockwise x1 at 30 m radius, then x1 at 60 m radius; same two circles again "
     f"counter-clockwise. {END}",
     "[Cr: 1, 30, cw, n, n] [Cr: 1, 60, cw, n, n] [Cr: 1, 30, ccw, n, n] [Cr: 1, 60, ccw, n, n]"),
    (f"{START} At 4 m depth, circle counter-clockwise twice with a 15 m radius, then repeat the ring twice as "
     f"wide. {END}", "[Cr: 2, 15, ccw, d, 4] [Cr: 2, 30, ccw, n, n]"),
    # a ripple of rings is the rings; a depth said for the rings is the first's, the rest hold it
    (f"{START} Ripple of three rings, 50 m, 100 m and 150 m radius, one clockwise turn each. {END}",
     "[Cr: 1, 50, cw, n, n] [Cr: 1, 100, cw, n, n] [Cr: 1, 150, cw, n, n]"),
    (f"{START} Then ripple out with four concentric orbits of 10, 25, 40 and 55 m radius, a turn each, "
     f"clockwise, 2 m off the seabed. {END}",
     "[Cr: 1, 10, cw, a, 2] [Cr: 1, 25, cw, n, n] [Cr: 1, 40, cw, n, n] [Cr: 1, 55, cw, n, n]"),
    # "two circles of 12 m radius": one circle flown twice
    (f"{START} Then two anticlockwise circles of 12 m radius at 2.5 m altitude. {END}", "[Cr: 2, 12, ccw, a, 2.5]"),
    # a compass word in the story ("the swell is from the north-west") is no leg when the leg says its own bearing
    (f"{START} The swell is from the north-west, so the lines must run with it: head 315 for 400 m at 25 m depth. {END}",
     "[Mv: 315, 400, 1, d, 25]"),
    # "her track" is a path, not survey lines; a participle after a leg is that leg's depth
    (f"{START} Steer on 135 for 700 m at 20 m depth, which follows her track. {END}", "[Mv: 135, 700, 1, d, 20]"),
    (f"{START} Next go 1050 m north east track right 490 m spacing 120 m. {END}",
     "[Mv: 45, 1050, 1, n, n] [Tr: right, 120, 490, n, n]"),
    (f"{START} Run her on a heading of 315 for 500 m at 1.2 m/s, descending to 40 m on that leg. Bring her up at "
     f"38.7968 N, 75.1535 W.", "[Mv: 315, 500, 1.2, d, 40]"),
    # a depth said after "and", right before the next command, is that command's
    (f"{START} Then north 150 m and, 4 m off the bottom, circle counterclockwise twice with a 20 m radius. {END}",
     "[Mv: 0, 150, 1, n, n] [Cr: 2, 20, ccw, a, 4]"),
    (f"{START} Next west 150 m and at 12 m depth circle counter-clockwise twice at 10 m radius. {END}",
     "[Mv: 270, 150, 1, n, n] [Cr: 2, 10, ccw, d, 12]"),
    (f"{START} Go southwest 400 m at 1.2 m/s and 25 m depth, circle once clockwise, radius 30 m. {END}",
     "[Mv: 225, 400, 1.2, d, 25] [Cr: 1, 30, cw, n, n]"),
    # a participle before survey lines is their depth
    (f"{START} Then, dropping to 2 m off the bottom for better resolution, run a lawnmower to the left with 20 m "
     f"between lines over an extent of 120 m. {END}", "[Tr: left, 20, 120, a, 2]"),
    # legs named with what they share before they are said: the shape's values
    (f"{START} All four sides at 1.5 m/s and 8 m above the bottom: 300 m to the north-east, 120 m to the "
     f"south-east, 300 m to the south-west and 120 m to the north-west. {END}",
     "[Mv: 45, 300, 1.5, a, 8] [Mv: 135, 120, 1.5, n, n] [Mv: 225, 300, 1.5, n, n] [Mv: 315, 120, 1.5, n, n]"),
    (f"{START} Three 300 m legs at 1.5 m/s and 4 m altitude, headings 060, 180, 300. {END}",
     "[Mv: 60, 300, 1.5, a, 4] [Mv: 180, 300, 1.5, n, n] [Mv: 300, 300, 1.5, n, n]"),
    (f"Pentagon over the seagrass, all legs 60 m at 0.8 m/s, 2 m off the bottom:\n1. {START}\n2. Bearing 000\n"
     f"3. Bearing 072\n4. Bearing 144\n5. {END}",
     "[Mv: 0, 60, 0.8, a, 2] [Mv: 72, 60, 0.8, n, n] [Mv: 144, 60, 0.8, n, n]"),
    # … but said after the legs they are the legs' ("…, all legs 6 m above the bottom")
    (f"{START} Pentagon, 200 m legs, bearings 0, 72, 144, all legs 6 m above the bottom. {END}",
     "[Mv: 0, 200, 1, a, 6] [Mv: 72, 200, 1, a, 6] [Mv: 144, 200, 1, a, 6]"),
    # a title before the start in its own sentence names no command; "so that it lines up" is no survey
    (f"CVOW pilot turbine scour rings {START} Go NE 300 m at 20 m depth, then three concentric circles clockwise, "
     f"radius 15 m, 30 m and 45 m, 2 turns each. {END}",
     "[Mv: 45, 300, 1, d, 20] [Cr: 2, 15, cw, n, n] [Cr: 2, 30, cw, n, n] [Cr: 2, 45, cw, n, n]"),
    (f"{START} Send it northeast for 400 m so that it lines up along the cable. Then mow the lawn to the right "
     f"with 20 m between lines covering 100 m. {END}", "[Mv: 45, 400, 1, n, n] [Tr: right, 20, 100, n, n]"),
    # "at 25 m depth: 200 m north, 200 m east": the cue ends the depth's phrase
    (f"{START} At 25 m depth: 200 m north, 200 m east, 200 m south. {END}",
     "[Mv: 0, 200, 1, d, 25] [Mv: 90, 200, 1, n, n] [Mv: 180, 200, 1, n, n]"),
    # "the circle should be 40 m in diameter": what the circle just said lacked
    (f"{START} Then circle it counter-clockwise twice; the circle should be 40 m in diameter. {END}",
     "[Cr: 2, 20, ccw, n, n]"),
    # "dive to 10 m, run …": the depth change is complete when a leg begins
    (f"{START} Dive to 10 m, run south-east 500 m along the cable. {END}", "[Az: d, 10] [Mv: 135, 500, 1, n, n]"),
    # "at the north end" is a place; "do the same at the south end" a repeat
    (f"{START} Run north 1.5 km. At the north end, orbit twice clockwise, 15 m radius. Then head back south 1.5 km "
     f"and do the same at the south end. {END}",
     "[Mv: 0, 1500, 1, n, n] [Cr: 2, 15, cw, n, n] [Mv: 180, 1500, 1, n, n] [Cr: 2, 15, cw, n, n]"),
    # "4 m between the vehicle and the seabed" is an altitude; "lines every 15 m" their spacing
    (f"{START} With 4 m between the vehicle and the seabed, steer south 220 m, then lay lines to the right every "
     f"15 m over 45 m. {END}", "[Mv: 180, 220, 1, a, 4] [Tr: right, 15, 45, n, n]"),
    # selectors pick commands out of the run just said: ordinals, "the last", "the other", long and short
    (f"{START} Go east 60 m, then three rings with radii of 12, 24 and 36 m, one turn each: the first clockwise, "
     f"the second counterclockwise, the third clockwise again. {END}",
     "[Mv: 90, 60, 1, n, n] [Cr: 1, 12, cw, n, n] [Cr: 1, 24, ccw, n, n] [Cr: 1, 36, cw, n, n]"),
    (f"{START} Circle it at radii of 8, 16 and 24 m, one turn each, the first two clockwise and the last "
     f"counter-clockwise. {END}", "[Cr: 1, 8, cw, n, n] [Cr: 1, 16, cw, n, n] [Cr: 1, 24, ccw, n, n]"),
    (f"{START} Legs of 200 m on 045, 300 m on 135, 200 m on 225 and 300 m on 315, in that order; the first two at "
     f"10 m depth and the last two at 14 m depth. {END}",
     "[Mv: 45, 200, 1, d, 10] [Mv: 135, 300, 1, n, n] [Mv: 225, 200, 1, d, 14] [Mv: 315, 300, 1, n, n]"),
    (f"{START} Head east for 180 m, then south-east for 120 m, then south for 200 m, the first two legs at 3 m "
     f"depth and the last at 6 m. {END}",
     "[Mv: 90, 180, 1, d, 3] [Mv: 135, 120, 1, n, n] [Mv: 180, 200, 1, d, 6]"),
    (f"{START} East 120 m, north 40 m, west 120 m and south 40 m, both long legs at 1.5 m/s and the short ones at "
     f"0.8 m/s. {END}",
     "[Mv: 90, 120, 1.5, n, n] [Mv: 0, 40, 0.8, n, n] [Mv: 270, 120, 1.5, n, n] [Mv: 180, 40, 0.8, n, n]"),
    (f"{START} Run south 240 m, then west 90 m, then north 240 m, and east 90 m to close it. The two long sides at "
     f"1.5 m/s, the two short ones at 0.7 m/s, and the whole rectangle at 30 m depth. {END}",
     "[Mv: 180, 240, 1.5, d, 30] [Mv: 270, 90, 0.7, n, n] [Mv: 0, 240, 1.5, n, n] [Mv: 90, 90, 0.7, n, n]"),
    # … but ordinals that give a list its values are the list's
    (f"{START} Do two rings around it, counter-clockwise, three laps each, the first on a 15 m radius and the "
     f"second on a 30 m radius. {END}", "[Cr: 3, 15, ccw, n, n] [Cr: 3, 30, ccw, n, n]"),
    # "all five legs" after the legs takes what is said before it too; a compass leg keeps its direction
    (f"{START} Go north 200 m, then on 072 for 200 m, then on 144 for 200 m. 1.2 m/s on all three legs, 10 m depth "
     f"throughout. {END}", "[Mv: 0, 200, 1.2, d, 10] [Mv: 72, 200, 1.2, n, n] [Mv: 144, 200, 1.2, n, n]"),
    (f"{START} Run on bearing 030 for 400 m, then on 150 for 400 m. Each leg at 0.8 m/s. {END}",
     "[Mv: 30, 400, 0.8, n, n] [Mv: 150, 400, 0.8, n, n]"),
    # a shape whose legs follow with their bearings; "on each of three bearings"
    (f"{START} Rectangle around the scour: on 045 for 400 m, on 135 for 150 m. All at 1.8 m/s. {END}",
     "[Mv: 45, 400, 1.8, n, n] [Mv: 135, 150, 1.8, n, n]"),
    (f"{START} Go 100 m on each of three bearings: 0, 72 and 144, in that order. {END}",
     "[Mv: 0, 100, 1, n, n] [Mv: 72, 100, 1, n, n] [Mv: 144, 100, 1, n, n]"),
    # a list's header line ("legs @1.5kt: …"); "turn east and run 180 m"; "all three" counts the list
    ("st 38.7969N 75.1538W | legs @1.5kt: E 250m, N 250m, W 250m | fin 38.7968N 75.1535W",
     "[Mv: 90, 250, 0.771666, n, n] [Mv: 0, 250, 0.771666, n, n] [Mv: 270, 250, 0.771666, n, n]"),
    (f"{START} Circle it once clockwise, radius 12 m. Then turn east and run 180 m. {END}",
     "[Cr: 1, 12, cw, n, n] [Mv: 90, 180, 1, n, n]"),
    (f"{START} Then orbit the mound with radii of 10, 20 and 30 m, once each, all three counter-clockwise. {END}",
     "[Cr: 1, 10, ccw, n, n] [Cr: 1, 20, ccw, n, n] [Cr: 1, 30, ccw, n, n]"),
    # "spaced 35 m across a 175 m block": each number its own cue
    (f"{START} Run lines to the right spaced 35 m across a 175 m block. {END}", "[Tr: right, 35, 175, n, n]"),
    # "repeat the last leg — south again 500 m"; "fly the same three rings as on T-112: …" says all of them
    (f"{START} Go south 500 m, then orbit the joint once clockwise at 25 m radius. After the orbit, repeat the "
     f"last leg, south again 500 m, and then finish. {END}",
     "[Mv: 180, 500, 1, n, n] [Cr: 1, 25, cw, n, n] [Mv: 180, 500, 1, n, n]"),
    (f"{START} Steer 310 for 200 m, and fly the same three rings as on T-112: clockwise, once each, 12, 24 and 36 m "
     f"radius. {END}", "[Mv: 310, 200, 1, n, n] [Cr: 1, 12, cw, n, n] [Cr: 1, 24, cw, n, n] [Cr: 1, 36, cw, n, n]"),
    # one length said twice ("half a nautical mile — 0.5 nmi —"); "once at a radius of 15 m, then once at 30"
    (f"{START} Transit east half a nautical mile — 0.5 nmi — at 2 knots. {END}", "[Mv: 90, 926, 1.028888, n, n]"),
    ("start at thirty eight point seven nine six nine north seventy five point one five three eight west and then "
     "loiter counter clockwise once at a radius of fifteen meters then once at thirty and once at forty five and "
     "then finish at thirty eight point seven nine six eight north seventy five point one five three five west",
     "[Cr: 1, 15, ccw, n, n] [Cr: 1, 30, ccw, n, n] [Cr: 1, 45, ccw, n, n]"),
    # a depth said as a change from the one held
    (f"{START} Go east 600 m at 7 m depth, then north 400 m 3 m shallower than that. {END}",
     "[Mv: 90, 600, 1, d, 7] [Mv: 0, 400, 1, d, 4]"),
    (f"{START} Dive to 45 m. Go south 700 m. Then 10 m shallower, orbit once cw at 20 m. {END}",
     "[Az: d, 45] [Mv: 180, 700, 1, n, n] [Cr: 1, 20, cw, d, 35]"),
    # a depth said last for a run of commands is the run's, from its first
    (f"{START} Circle cw at 12 m, then ccw at 24 m, then cw at 36 m, one turn each, 7 m deep. {END}",
     "[Cr: 1, 12, cw, d, 7] [Cr: 1, 24, ccw, n, n] [Cr: 1, 36, cw, n, n]"),
    (f"{START} Run 250 m on bearing 045, 250 m on bearing 135, 250 m on bearing 225, at 10 m depth. {END}",
     "[Mv: 45, 250, 1, d, 10] [Mv: 135, 250, 1, n, n] [Mv: 225, 250, 1, n, n]"),
    # "do one lap each on radii of …" is circles; "keep 2 m above the bottom, and spiral …" the spiral's
    (f"{START} Head out east 150 m, and at 10 m depth do one lap each on radii of 20, 40 and 60 meters, all of "
     f"them clockwise. {END}",
     "[Mv: 90, 150, 1, n, n] [Cr: 1, 20, cw, d, 10] [Cr: 1, 40, cw, n, n] [Cr: 1, 60, cw, n, n]"),
    (f"{START} Go east 80 m, keep 2 m above the bottom, and spiral out clockwise five turns to 50 m. {END}",
     "[Mv: 90, 80, 1, n, n] [Sp: 5, 50, cw, a, 2]"),
    # "then do it again at 30 m radius and once more at 45 m": two repeats
    (f"{START} Circle counterclockwise three times at 15 m radius, then do it again at 30 m radius and once more "
     f"at 45 m. {END}", "[Cr: 3, 15, ccw, n, n] [Cr: 3, 30, ccw, n, n] [Cr: 3, 45, ccw, n, n]"),
    # a list's lines said by their radius alone under a title that names rings
    ("Rings (all cw, one lap each)\n1. Start at 38.7969 N, 75.1538 W\n2. Radius 15 m\n3. Radius 30 m\n"
     "4. End at 38.7968 N, 75.1535 W", "[Cr: 1, 15, cw, n, n] [Cr: 1, 30, cw, n, n]"),
    # values said by pointing at ones said before
    (f"{START} Transit east 1000 m at 4 knots, then swing around north 600 ft at half that speed. {END}",
     "[Mv: 90, 1000, 2.057776, n, n] [Mv: 0, 182.88, 1.028888, n, n]"),
    (f"{START} Go east 600 m at 7 m depth, then north 400 m at 4 m depth, then west 600 m at the same depth as the "
     f"first leg. {END}", "[Mv: 90, 600, 1, d, 7] [Mv: 0, 400, 1, d, 4] [Mv: 270, 600, 1, d, 7]"),
    (f"We'll give it 1.5 knots to save battery. {START} Steer south-west for 1200 m at that speed. {END}",
     "[Mv: 225, 1200, 0.771666, n, n]"),
    # "spiral out in four clockwise turns": its turns, whatever is before them
    (f"{START} Spiral out in four clockwise turns to 30 m. {END}", "[Sp: 4, 30, cw, n, n]"),
    # "both of the first two legs at 0.8 m/s: …" is for those two only
    (f"{START} Both of the first two legs at 0.8 m/s: east 120 m, then north 120 m. After that, west 120 m. {END}",
     "[Mv: 90, 120, 0.8, n, n] [Mv: 0, 120, 0.8, n, n] [Mv: 270, 120, 1, n, n]"),
    # what every leg of the plan shares, said before the start, holds across other commands
    (f"All three straight legs in this plan run at 1.5 m/s. {START} Go south-east 500 m, then lawnmower to the left "
     f"with 25 m spacing and 100 m extent. Then go south-west 400 m and south-east 500 m. {END}",
     "[Mv: 135, 500, 1.5, n, n] [Tr: left, 25, 100, n, n] [Mv: 225, 400, 1.5, n, n] [Mv: 135, 500, 1.5, n, n]"),
    # "each leg at 1.2 m/s, and the first leg at 8 m depth, the rest holding that depth"
    (f"{START} Go north 250 m, then east 400 m, then south 500 m. Each leg at 1.2 m/s, and the first leg at 8 m "
     f"depth, the rest holding that depth. {END}",
     "[Mv: 0, 250, 1.2, d, 8] [Mv: 90, 400, 1.2, n, n] [Mv: 180, 500, 1.2, n, n]"),
    # a count said with the verb before the head word is the head's
    (f"{START} Then come up to 5 m above the seabed and put two circles on the contact, the first of 10 m radius and "
     f"the second of 20 m, both counter-clockwise, one turn each. {END}",
     "[Az: a, 5] [Cr: 1, 10, ccw, n, n] [Cr: 1, 20, ccw, n, n]"),
    # classes of set L: "no depth change", "to set the line direction", "after that, climb to 3 m and run …"
    (f"{START} Run north 300 m first to set the line direction, then mow the lawn to the right with 30 m between "
     f"lines over a 150 m extent — no depth change for any of it. {END}",
     "[Mv: 0, 300, 1, n, n] [Tr: right, 30, 150, n, n]"),
    (f"{START} Loiter once clockwise, 40 m radius. After that, climb to 3 m and run back south 400 m. {END}",
     "[Cr: 1, 40, cw, n, n] [Az: d, 3] [Mv: 180, 400, 1, n, n]"),
    # "… and west 150 m — long sides at 1.5 m/s, short sides at 1 m/s"
    (f"{START} Run north 400 m, east 150 m, south 400 m and west 150 m — long sides at 1.5 m/s, short sides at "
     f"1 m/s. {END}",
     "[Mv: 0, 400, 1.5, n, n] [Mv: 90, 150, 1, n, n] [Mv: 180, 400, 1.5, n, n] [Mv: 270, 150, 1, n, n]"),
    # a list's sub-items said by their radius alone; "orbit once more at 24 m, same direction"
    ("Sweeps\n1. Start at 38.7969 N, 75.1538 W\n2. Circles, all clockwise, one turn each:\n   a. 10 m\n   b. 20 m\n"
     "3. Orbit once more at 30 m, same direction\n4. End at 38.7968 N, 75.1535 W",
     "[Cr: 1, 10, cw, n, n] [Cr: 1, 20, cw, n, n] [Cr: 1, 30, cw, n, n]"),
    # a spreadsheet's cells: "dep 30ft, hdg 315 …" and tabs
    ("st 38.7969N 75.1538W, dep 30ft, hdg 315 0.5nm @1.8kt, fin 38.7968N 75.1535W",
     "[Az: d, 9.144] [Mv: 315, 926, 0.925999, n, n]"),
    ("strt 38.7969,-75.1538\tdpt 15\tcrs 180 600m\tend 38.7968,-75.1535", "[Az: d, 15] [Mv: 180, 600, 1, n, n]"),
    # "surface at <end>" is the end, not a change of depth; a note without numbers is no command
    (f"{START} Go down to 12 m; go east 300 m; surface at 38.7968 N, 75.1535 W.", "[Az: d, 12] [Mv: 90, 300, 1, n, n]"),
    (f"Plan\n1. {START}\n2. Orbit twice clockwise, radius 20 m\nNote: the hull lies on her starboard side, keep "
     f"clear of the masts.\n3. {END}", "[Cr: 2, 20, cw, n, n]"),
    # classes of set M: a speed said after a list is every leg's; repeats of the first pass, of a
    # leg and an orbit, of a sentence 2 m deeper; words after the end position that say no value
    (f"{START} Run a pentagon: 80 m on bearings 0, 72 and 144, in that order, at 1.3 m/s. {END}",
     "[Mv: 0, 80, 1.3, n, n] [Mv: 72, 80, 1.3, n, n] [Mv: 144, 80, 1.3, n, n]"),
    (f"{START} Firstly travel north 250 m at 3 m depth; thereafter run south 250 m at 9 m depth; thereafter repeat "
     f"the first pass at 15 m depth, north 250 m. {END}",
     "[Mv: 0, 250, 1, d, 3] [Mv: 180, 250, 1, d, 9] [Mv: 0, 250, 1, d, 15]"),
    (f"{START} Firstly run south 300 m at 14 m depth. Thereafter repeat the previous pass 8 m shallower, heading "
     f"north 300 m. {END}", "[Mv: 180, 300, 1, d, 14] [Mv: 0, 300, 1, d, 6]"),
    (f"{START} Go 100 m on bearing 300 at 5 m depth and orbit twice clockwise at 8 m radius, then repeat that leg and "
     f"that same orbit. {END}",
     "[Mv: 300, 100, 1, d, 5] [Cr: 2, 8, cw, n, n] [Mv: 300, 100, 1, n, n] [Cr: 2, 8, cw, n, n]"),
    (f"{START} Firstly, at 3 m depth, go 60 m on bearing 010 and orbit the dolphin once clockwise at 7 m radius; "
     f"thereafter do the same again 2 m deeper. {END}",
     "[Mv: 10, 60, 1, d, 3] [Cr: 1, 7, cw, n, n] [Mv: 10, 60, 1, d, 5] [Cr: 1, 7, cw, n, n]"),
    (f"{START} Head south 130 m. {END} Please don't go any further south, there's a cable there.",
     "[Mv: 180, 130, 1, n, n]"),
    # "drop into a lawnmower"; "which is 0.5 m/s" said twice; "once on 24 m"
    (f"{START} Head NNE 250 m, and once it gets there drop into a lawnmower to the left, 20 m spacing, 100 m extent. "
     f"{END}", "[Mv: 22.5, 250, 1, n, n] [Tr: left, 20, 100, n, n]"),
    (f"{START} Send it east 90 m at half a metre per second, which is 0.5 m/s. {END}", "[Mv: 90, 90, 0.5, n, n]"),
    (f"{START} At 5 m depth orbit counter clockwise three times on radius 8 m, thereafter twice on 16 m and once on "
     f"24 m. {END}", "[Cr: 3, 8, ccw, d, 5] [Cr: 2, 16, ccw, n, n] [Cr: 1, 24, ccw, n, n]"),
    # "with the long sides at 1.5 m/s and the short sides at 1 m/s, everything at 7 m depth"
    (f"{START} Go east 300 m, north 120 m, west 300 m and south 120 m, with the long sides at 1.5 m/s and the short "
     f"sides at 1 m/s, everything at 7 m depth. {END}",
     "[Mv: 90, 300, 1.5, d, 7] [Mv: 0, 120, 1, n, n] [Mv: 270, 300, 1.5, n, n] [Mv: 180, 120, 1, n, n]"),
    # classes of set K: the head named in the story, its values after the start; "out to 50 m" is a radius;
    # "loop it three times: radii of …" counts circles; a spiral mentioned in the story is not one more
    ("Please spiral out over the rock at 38.7969 N, 75.1538 W: start there, 2 m off the seabed, 4 turns ccw, 50 m "
     "radius, then recover at 38.7968 N, 75.1535 W.", "[Sp: 4, 50, ccw, a, 2]"),
    (f"{START} The students want a simple spiral so they can practise. Descend to 7 m first, then spiral outwards "
     f"clockwise, five turns, out to 50 m. {END}", "[Az: d, 7] [Sp: 5, 50, cw, n, n]"),
    (f"{START} Keeping 4 m above the bottom, loop it three times: with radii of 6, 12 and 18 m, all anticlockwise. {END}",
     "[Cr: 1, 6, ccw, a, 4] [Cr: 1, 12, ccw, n, n] [Cr: 1, 18, ccw, n, n]"),
    ("st 38.7969N 75.1538W -> 030/200 -> 150/200 -> fin 38.7968N 75.1535W", "[Mv: 30, 200, 1, n, n] [Mv: 150, 200, 1, n, n]"),
    ("st 38.7969N 75.1538W | N 100 | E 100 | S 100 | fin 38.7968N 75.1535W",
     "[Mv: 0, 100, 1, n, n] [Mv: 90, 100, 1, n, n] [Mv: 180, 100, 1, n, n]"),
    ("Ripple\n- Start at 38.7969 N, 75.1538 W\n- Ring 1: 10 m radius, clockwise, 2 turns\n- Ring 2: 20 m radius, "
     "anticlockwise, 2 turns\n- End at 38.7968 N, 75.1535 W", "[Cr: 2, 10, cw, n, n] [Cr: 2, 20, ccw, n, n]"),
    (f"{START} Then transects, both at 0.7 m/s: bearing 045 for 250 m and bearing 225 for 250 m. {END}",
     "[Mv: 45, 250, 0.7, n, n] [Mv: 225, 250, 0.7, n, n]"),
    # "…, all legs being run at a depth of 5 m" / "every side being run at 1.5 m/s": the run's, passive
    (f"{START} Around a square, 200 m north, then 200 m east and finally 200 m west, all legs being run at a depth of "
     f"5 m. {END}", "[Mv: 0, 200, 1, d, 5] [Mv: 90, 200, 1, n, n] [Mv: 270, 200, 1, n, n]"),
    (f"{START} Running 500 m on bearing 90, then 500 m on bearing 210, every side being run at 1.5 m/s and 4 m off "
     f"the bottom. {END}", "[Mv: 90, 500, 1.5, a, 4] [Mv: 210, 500, 1.5, n, n]"),
    # "in turn" is no count of turns; "compare the two." is a pronoun
    (f"{START} Run 300 m on each of the bearings 0, 72 and 144 in turn. {END}",
     "[Mv: 0, 300, 1, n, n] [Mv: 72, 300, 1, n, n] [Mv: 144, 300, 1, n, n]"),
    (f"{START} Spiral out clockwise twice to a 20 m radius. The learners want to compare the two. {END}",
     "[Sp: 2, 20, cw, n, n]"),
    # "heading 060 for 150 then 180 for 150": each bare pair a leg; a pattern named before it is said
    ("start at thirty eight point seven nine six nine north seventy five point one five three eight west go heading "
     "zero six zero for one fifty then one eight zero for one fifty then end at thirty eight point seven nine six "
     "eight north seventy five point one five three five west", "[Mv: 60, 150, 1, n, n] [Mv: 180, 150, 1, n, n]"),
    (f"{START} The students voted for a proper lawnmower, so first have it dive to 6 m, then run east 150 m. Once it "
     f"gets there, mow to the left with lines 25 m apart over 100 m. {END}",
     "[Az: d, 6] [Mv: 90, 150, 1, n, n] [Tr: left, 25, 100, n, n]"),
    # shorthand of set P: cells, arrows, glued altitudes, "x3 each", a cue after a pause
    ("st 38.7969N 75.1538W → dep 20 → 045 1km → orb x2 r30 cw → fin 38.7968N 75.1535W",
     "[Az: d, 20] [Mv: 45, 1000, 1, n, n] [Cr: 2, 30, cw, n, n]"),
    ("st 38.7969N 75.1538W // 180 350m dpt 10 // loops r12 r24 ccw x3 each // fin 38.7968N 75.1535W",
     "[Mv: 180, 350, 1, d, 10] [Cr: 3, 12, ccw, n, n] [Cr: 3, 24, ccw, n, n]"),
    ("st 38.7969N 75.1538W; brg 315 350m a5 @0.8; spir cw 6T r70 a4; fin 38.7968N 75.1535W",
     "[Mv: 315, 350, 0.8, a, 5] [Sp: 6, 70, cw, a, 4]"),
    ("ST 38.7969N 75.1538W / BOX DPT 6: HDG 000 400YD, HDG 090 400YD / FIN 38.7968N 75.1535W",
     "[Mv: 0, 365.76, 1, d, 6] [Mv: 90, 365.76, 1, n, n]"),
    ("start,38.7969,-75.1538\nhex,side 150m,hdgs 000 120 240,spd 1.2m/s\nend,38.7968,-75.1535",
     "[Mv: 0, 150, 1.2, n, n] [Mv: 120, 150, 1.2, n, n] [Mv: 240, 150, 1.2, n, n]"),
    ("start,38.7969,-75.1538\nmove,hdg 090,250m,0.7m/s\nlawnmower,R,sp 10m,ext 60m\nend,38.7968,-75.1535",
     "[Mv: 90, 250, 0.7, n, n] [Tr: right, 10, 60, n, n]"),
    # the sentences after the end position's are the story's (set P's sign-offs) …
    (f"{START} Go north 100 m, then circle twice clockwise with a 20 m radius. {END} Ferries run every 40 minutes, "
     "it's minus 12 on deck and the swell stays under a 1-metre chop until eight. Thanks a million!",
     "[Mv: 0, 100, 1, n, n] [Cr: 2, 20, cw, n, n]"),
    # … unless one gives the legs a value
    ("1. Start at 38.7969 N, 75.1538 W\n2. North 300 m\n3. East 300 m\n4. End at 38.7968 N, 75.1535 W\n"
     "Note: all legs at 1.2 m/s and 5 m depth.", "[Mv: 0, 300, 1.2, d, 5] [Mv: 90, 300, 1.2, n, n]"),
    (f"{START} Head due west for 180 m. When it has finished, it can surface and wait for us at 38.7968 N, 75.1535 W.",
     "[Mv: 270, 180, 1, n, n]"),
    (f"{START} Spiral outward counter-clockwise, five turns to a radius of 60 m. When it has finished spiralling it "
     f"should come up. {END}", "[Sp: 5, 60, ccw, n, n]"),
    # "every ring …" names the rings just said: no new ring
    (f"{START} Fly three rings with radii of 10, 20 and 30 m, twice around each, every ring counter-clockwise, at "
     f"8 m depth. {END}", "[Cr: 2, 10, ccw, d, 8] [Cr: 2, 20, ccw, n, n] [Cr: 2, 30, ccw, n, n]"),
    # a depth said after a leg's "and", before "run a lawnmower", is the lawnmower's; "wherever the
    # lawnmower finishes" is the one just said
    (f"{START} Go 250 m east and, 5 m above the seabed, run a lawnmower to the left, 25 m spacing and 100 m extent, "
     f"and, wherever the lawnmower finishes, orbit once clockwise at a 30 m radius. {END}",
     "[Mv: 90, 250, 1, n, n] [Tr: left, 25, 100, a, 5] [Cr: 1, 30, cw, n, n]"),
    # "Everything at …" after the legs is every leg's; a leg said whole in a cell, then the next
    (f"{START} Head north 200 m, then east 120 m, then south 80 m. Everything at 1.2 m/s and 5 m depth. {END}",
     "[Mv: 0, 200, 1.2, d, 5] [Mv: 90, 120, 1.2, n, n] [Mv: 180, 80, 1.2, n, n]"),
    ("st 38.7969, -75.1538, 380m brg240, 380m hdg 300, N 380m, rec 38.7968, -75.1535",
     "[Mv: 240, 380, 1, n, n] [Mv: 300, 380, 1, n, n] [Mv: 0, 380, 1, n, n]"),
    # each radius with its own turns, a circle each
    ("start=38.7969,-75.1538 | alt=3 | circles cw: r=10m x2, r=20m x2, r=30m x1 | end=38.7968,-75.1535",
     "[Az: a, 3] [Cr: 2, 10, cw, n, n] [Cr: 2, 20, cw, n, n] [Cr: 1, 30, cw, n, n]"),
    # "everything at …" said after the last leg, in its sentence, is every leg's; "the middle one"
    (f"{START} Run east 400 m, then south 150 m, then west 400 m, everything at 1.5 m/s and 5 m deep. {END}",
     "[Mv: 90, 400, 1.5, d, 5] [Mv: 180, 150, 1.5, n, n] [Mv: 270, 400, 1.5, n, n]"),
    (f"{START} Three rings, all clockwise, twice round each, with radii of 25, 50 and 75 m: the inner one at 3 m "
     f"altitude, the middle one at 6 m and the outer one at 9 m altitude. {END}",
     "[Cr: 2, 25, cw, a, 3] [Cr: 2, 50, cw, a, 6] [Cr: 2, 75, cw, a, 9]"),
    # a note after the end that gives every leg a value, in brackets
    ("1. Start at 38.7969 N, 75.1538 W\n2. 400 m on bearing 020\n3. 200 m on bearing 110\n4. End at 38.7968 N, "
     "75.1535 W\n(all at 1.8 m/s)", "[Mv: 20, 400, 1.8, n, n] [Mv: 110, 200, 1.8, n, n]"),
    # repeats that grow, said once for all of them
    (f"{START} Circle once clockwise at a 20 m radius, then do that twice more, each time 10 m wider. {END}",
     "[Cr: 1, 20, cw, n, n] [Cr: 1, 30, cw, n, n] [Cr: 1, 40, cw, n, n]"),
    # compass words that say why, around a lawnmower's side: "the north face", "the lines step south",
    # "the north side on that heading"
    (f"{START} Run east for 300 m past the north face; after that, lawnmower to starboard (on that heading the "
     f"lines step south) with 30 m line spacing across a 150 m extent. {END}",
     "[Mv: 90, 300, 1, n, n] [Tr: right, 30, 150, n, n]"),
    (f"{START} Run east 500 m, then lawnmower to the left, which is the north side on that heading, 25 m between "
     f"lines over a 125 m extent. {END}", "[Mv: 90, 500, 1, n, n] [Tr: left, 25, 125, n, n]"),
    # of set T: a speed for "all straight legs", said before them, holds past the circles between them
    (f"{START} All straight legs at 1.4 m/s. Go south 80 m, then east 80 m. There, circle once clockwise at 10 m "
     f"radius. Then carry on north 80 m and west 80 m. {END}",
     "[Mv: 180, 80, 1.4, n, n] [Mv: 90, 80, 1.4, n, n] [Cr: 1, 10, cw, n, n] [Mv: 0, 80, 1.4, n, n] "
     "[Mv: 270, 80, 1.4, n, n]"),
    # what is said before a shape is the shape's: its speed every side's, its altitude from the first
    (f"{START} At 1.6 m/s and 4 m off the bottom, fly a box of 70 m sides: east, south, west, north. {END}",
     "[Mv: 90, 70, 1.6, a, 4] [Mv: 180, 70, 1.6, n, n] [Mv: 270, 70, 1.6, n, n] [Mv: 0, 70, 1.6, n, n]"),
    # a transect with a bearing and a distance is a leg; "at 2 knots again" is the value again
    (f"{START} First transect 1.2 km on 100 at 2 knots, then 300 m on 190, and finally 1.2 km on 280 at 2 knots "
     f"again. {END}",
     "[Mv: 100, 1200, 1.028888, n, n] [Mv: 190, 300, 1, n, n] [Mv: 280, 1200, 1.028888, n, n]"),
    # "that westbound leg" names the leg said; "survey to the left: …" is a lawnmower; "bring it up to 2 m" a depth
    (f"{START} Go west 200 m. That westbound leg is the template for the lines: survey to the left, 20 m spacing, "
     f"80 m extent. When the survey is done, bring the vehicle up to 2 m. {END}",
     "[Mv: 270, 200, 1, n, n] [Tr: left, 20, 80, n, n] [Az: d, 2]"),
    # repeats of a group: the pattern again "N m further <compass>" (a leg there first), "once more another …",
    # "that pair twice more", "the same ripple again" (every ring of it), "repeat that ripple 2 m shallower"
    (f"{START} Head east 100 m and orbit once clockwise with a 15 m radius. Then the same again 40 m further east, "
     f"and once more another 40 m further east. {END}",
     "[Mv: 90, 100, 1, n, n] [Cr: 1, 15, cw, n, n] [Mv: 90, 40, 1, n, n] [Cr: 1, 15, cw, n, n] "
     "[Mv: 90, 40, 1, n, n] [Cr: 1, 15, cw, n, n]"),
    (f"{START} Spiral out clockwise, three turns, radius 20 m. Then the same spiral again, centred 60 m further "
     f"south. {END}", "[Sp: 3, 20, cw, n, n] [Mv: 180, 60, 1, n, n] [Sp: 3, 20, cw, n, n]"),
    (f"{START} At 5 m depth, go 80 m on 045 and then 80 m on 135; repeat that pair twice more. {END}",
     "[Mv: 45, 80, 1, d, 5] [Mv: 135, 80, 1, n, n] [Mv: 45, 80, 1, n, n] [Mv: 135, 80, 1, n, n] "
     "[Mv: 45, 80, 1, n, n] [Mv: 135, 80, 1, n, n]"),
    (f"{START} At 8 m depth go north 50 m, then fly a two-ring ripple, radii 10 and 20 m, clockwise, once round "
     f"each. After that, move east 90 m and do the same ripple again. {END}",
     "[Mv: 0, 50, 1, d, 8] [Cr: 1, 10, cw, n, n] [Cr: 1, 20, cw, n, n] [Mv: 90, 90, 1, n, n] "
     "[Cr: 1, 10, cw, n, n] [Cr: 1, 20, cw, n, n]"),
    (f"{START} At 10 m depth go west 60 m, then fly circles of radius 15 and 25 m, clockwise, once each. Then "
     f"repeat that ripple 2 m shallower. {END}",
     "[Mv: 270, 60, 1, d, 10] [Cr: 1, 15, cw, n, n] [Cr: 1, 25, cw, n, n] [Cr: 1, 15, cw, d, 8] "
     "[Cr: 1, 25, cw, n, n]"),
    # circles said after a lawnmower in its sentence, with their direction; bearings listed after a length,
    # a circle "after each of the three legs"; legs picked out after a shape's last compass point
    (f"{START} Go north 100 m, then run a lawnmower to the right with 20 m spacing and 80 m extent, and when the "
     f"lines are done make two counter-clockwise circles of 15 m radius. {END}",
     "[Mv: 0, 100, 1, n, n] [Tr: right, 20, 80, n, n] [Cr: 2, 15, ccw, n, n]"),
    (f"{START} Legs of 120 m on 090, 210 and 330, in that order; after each of the three legs, circle once "
     f"clockwise at a 6 m radius. {END}",
     "[Mv: 90, 120, 1, n, n] [Cr: 1, 6, cw, n, n] [Mv: 210, 120, 1, n, n] [Cr: 1, 6, cw, n, n] "
     "[Mv: 330, 120, 1, n, n] [Cr: 1, 6, cw, n, n]"),
    (f"{START} A square of 50 m sides, north first, then east, south and west, with the first two legs at 2 m "
     f"altitude and the last two at 4 m altitude. {END}",
     "[Mv: 0, 50, 1, a, 2] [Mv: 90, 50, 1, n, n] [Mv: 180, 50, 1, a, 4] [Mv: 270, 50, 1, n, n]"),
    # legs said as a count and two directions in turn; "All four at …" every leg of the run just said
    (f"{START} Four legs of 150 m each, alternating between bearing 030 and bearing 120, starting with 030. All "
     f"four at 1.4 m/s and 6 m depth. {END}",
     "[Mv: 30, 150, 1.4, d, 6] [Mv: 120, 150, 1.4, n, n] [Mv: 30, 150, 1.4, n, n] [Mv: 120, 150, 1.4, n, n]"),
    (f"{START} Three legs of 100 m, alternating north-west and north-east, starting north-east. {END}",
     "[Mv: 45, 100, 1, n, n] [Mv: 315, 100, 1, n, n] [Mv: 45, 100, 1, n, n]"),
    # values said by reference to the first block: "again at the first altitude", "the same spacing and
    # extent as the first block", "on the same side"; "survey the second block to the right" a lawnmower
    (f"{START} At 4 m altitude, go east 300 m and mow the lawn to the left with 30 m spacing, 120 m extent. Then, "
     f"again at the first altitude, go north 200 m and run a finer lawnmower on the same side, 15 m spacing and "
     f"60 m extent. {END}",
     "[Mv: 90, 300, 1, a, 4] [Tr: left, 30, 120, n, n] [Mv: 0, 200, 1, a, 4] [Tr: left, 15, 60, n, n]"),
    (f"{START} Run west 400 m, then lawnmower to the right, 40 m spacing, 160 m extent. After that go south 200 m and "
     f"survey the second block to the left with the same spacing and extent as the first block. {END}",
     "[Mv: 270, 400, 1, n, n] [Tr: right, 40, 160, n, n] [Mv: 180, 200, 1, n, n] [Tr: left, 40, 160, n, n]"),
    # a transcript: the cue between two numbers is the one said after "at"
    ("start thirty eight point seven nine six nine north seventy five point one five three eight west drive a "
     "diamond at three meters altitude two hundred meters per side north east then south east then south west "
     "then north west and end at thirty eight point seven nine six eight north seventy five point one five three "
     "five west",
     "[Mv: 45, 200, 1, a, 3] [Mv: 135, 200, 1, n, n] [Mv: 225, 200, 1, n, n] [Mv: 315, 200, 1, n, n]"),
    # a cue that ends one number's phrase before a pause is not the next number's
    (f"{START} Drive a rectangle at 3 m altitude: 300 m east, 100 m south, 300 m west, 100 m north. {END}",
     "[Mv: 90, 300, 1, a, 3] [Mv: 180, 100, 1, n, n] [Mv: 270, 300, 1, n, n] [Mv: 0, 100, 1, n, n]"),
    (f"{START} Go 150 m on bearing 000 at 5 m depth, 150 m on bearing 120 at 10 m depth, then 150 m on bearing "
     f"240 at 15 m depth. {END}", "[Mv: 0, 150, 1, d, 5] [Mv: 120, 150, 1, d, 10] [Mv: 240, 150, 1, d, 15]"),
    # "150 m at 072": a bearing after a leg's length (and no list unit for a bearing written with its zero)
    (f"{START} Pentagon, 120 m sides: go 120 m at bearing 000, 120 m at 072, 120 m at 144, 120 m at 216 and 120 m "
     f"at 288. {END}",
     "[Mv: 0, 120, 1, n, n] [Mv: 72, 120, 1, n, n] [Mv: 144, 120, 1, n, n] [Mv: 216, 120, 1, n, n] "
     "[Mv: 288, 120, 1, n, n]"),
    # a depth said after the last side's compass point, past a pause, is the shape's
    (f"{START} Square, 200 m sides, N-E-S-W, at 20 m depth. {END}",
     "[Mv: 0, 200, 1, d, 20] [Mv: 90, 200, 1, n, n] [Mv: 180, 200, 1, n, n] [Mv: 270, 200, 1, n, n]"),
    # the numbers listed after a shape's colon are its legs' bearings
    ("st 38.7969N 75.1538W / dpt 5 / hex 80m legs: 000, 060, 120, 180, 240, 300 / fin 38.7968N 75.1535W",
     "[Az: d, 5] [Mv: 0, 80, 1, n, n] [Mv: 60, 80, 1, n, n] [Mv: 120, 80, 1, n, n] [Mv: 180, 80, 1, n, n] "
     "[Mv: 240, 80, 1, n, n] [Mv: 300, 80, 1, n, n]"),
    # a repeat "the other way round"; "same direction" for a ring said after another
    (f"{START} Spiral out counter-clockwise, five turns to 40 m, then do the same spiral the other way round. {END}",
     "[Sp: 5, 40, ccw, n, n] [Sp: 5, 40, cw, n, n]"),
    (f"{START} Circle once counter-clockwise with a 15 m radius; after that, one lap of a wider ring of 30 m "
     f"radius, same direction. {END}", "[Cr: 1, 15, ccw, n, n] [Cr: 1, 30, ccw, n, n]"),
    # read from set S after its fresh figure (its one silent wrong mission): "loiter one full circle" is the
    # loiter's turn, "a ring of imagery" what it gives
    (f"{START} Head north-west 200 m and, once it gets there, loiter one full circle clockwise, 15 m radius, so we get "
     f"a ring of imagery. {END}", "[Mv: 315, 200, 1, n, n] [Cr: 1, 15, cw, n, n]"),
    # a depth said of "the first leg" / "the first one" is that leg's, not a change of its own
    (f"{START} Six legs of 100 m each on bearings 000, 060, 120, 180, 240 and 300, in that order, the first one "
     f"descending to 20 m depth and the rest holding it. {END}",
     "[Mv: 0, 100, 1, d, 20] [Mv: 60, 100, 1, n, n] [Mv: 120, 100, 1, n, n] [Mv: 180, 100, 1, n, n] "
     "[Mv: 240, 100, 1, n, n] [Mv: 300, 100, 1, n, n]"),
    (f"{START} Run the first leg at 15 m depth; the rest simply hold that depth. The three legs are on bearings "
     f"30, 150 and 270, in that order, each 300 m long. {END}",
     "[Mv: 30, 300, 1, d, 15] [Mv: 150, 300, 1, n, n] [Mv: 270, 300, 1, n, n]"),
    # ("the first thing after the start is a descent to 12 m" is a depth change of its own)
    (f"{START} The first thing is a descent to 12 m depth. Then proceed on bearing 340 for 250 m. {END}",
     "[Az: d, 12] [Mv: 340, 250, 1, n, n]"),
    # round 7, from sets R and S (studied once U and V were the fresh pair)
    # a depth cue between a length and a bare number is the bare number's: "hdg 180 800m dpt 9 spd 1.5"
    ("st 38.7969N 75.1538W; hdg 180 800m dpt 9 spd 1.5; fin 38.7968N 75.1535W", "[Mv: 180, 800, 1.5, d, 9]"),
    # a lawnmower's side said last in its cell; a bearing word after a depth change starts the leg (spoken)
    ("st 38.7969N 75.1538W; LM sp20 ext100 L; fin 38.7968N 75.1535W", "[Tr: left, 20, 100, n, n]"),
    ("start at thirty eight point seven nine six nine north seventy five point one five three eight west dive to "
     "fifteen meters course zero four five for six hundred meters and end at thirty eight point seven nine six eight "
     "north seventy five point one five three five west", "[Az: d, 15] [Mv: 45, 600, 1, n, n]"),
    # what none of a run of rings said, said after it with "each", is every ring's
    ("st 38.7969N 75.1538W / N 80m / orb r8 cw, r16 cw (2 turns ea) / fin 38.7968N 75.1535W",
     "[Mv: 0, 80, 1, n, n] [Cr: 2, 8, cw, n, n] [Cr: 2, 16, cw, n, n]"),
    # "…, but before that leg she should dive to 8 m": the depth change first
    (f"{START} She will run north 300 m at 1.5 m/s, but before that leg she should dive to 12 m. {END}",
     "[Az: d, 12] [Mv: 0, 300, 1.5, n, n]"),
    # "a second circle like the first but with a radius 10 m larger": the first again, changed
    (f"{START} Circle once clockwise at 15 m radius, then a second circle like the first but with a radius 5 m "
     f"larger. {END}", "[Cr: 1, 15, cw, n, n] [Cr: 1, 20, cw, n, n]"),
    # a place described by a length and a compass point, then gone to "there"
    (f"The wreck sits 90 m north-east of the launch point, {START[:-1]}, so send it there first at 6 m depth. {END}",
     "[Mv: 45, 90, 1, d, 6]"),
    (f"{START} The first buoy is 200 m due east: she should go there at 4 m depth and circle it once clockwise at 10 m "
     f"radius. The second buoy lies 100 m due south of the first, and there I'd like the same again. {END}",
     "[Mv: 90, 200, 1, d, 4] [Cr: 1, 10, cw, n, n] [Mv: 180, 100, 1, n, n] [Cr: 1, 10, cw, n, n]"),
    # "across-track" is a width, "a full nautical mile" one, "two full turns … 30 m out" a circle, and a depth
    # reached "as she goes" the leg's
    (f"{START} Lawnmower on the right, lines 20 m apart covering 100 m across-track, all of them at 3 m altitude. {END}",
     "[Tr: right, 20, 100, a, 3]"),
    (f"{START} She goes east a full nautical mile, going down to 18 m depth as she goes. Then two full turns "
     f"anticlockwise around that spot, 30 m out. {END}", "[Mv: 90, 1852, 1, d, 18] [Cr: 2, 30, ccw, n, n]"),
    # "rings one inside the other" counts nothing; "to the left of the transit line" names a line; what is said
    # "for the spiral" after it is the spiral's; a side said before "by a lawnmower" and "a 3-turn" before
    # "anticlockwise spiral" are theirs
    (f"{START} Three rings, one inside the other, with radii of 10, 20 and 30 m, all clockwise, a single lap each. "
     f"{END}", "[Cr: 1, 10, cw, n, n] [Cr: 1, 20, cw, n, n] [Cr: 1, 30, cw, n, n]"),
    (f"{START} It transits 200 m on a bearing of 060 and covers the bed with a lawnmower to the left of the transit "
     f"line, 30 m spacing and 150 m extent. {END}", "[Mv: 60, 200, 1, n, n] [Tr: left, 30, 150, n, n]"),
    (f"{START} Steer east for 300 m. Then spiral out five turns anticlockwise to 50 m, and for the spiral please keep "
     f"her 3 m above the bottom. {END}", "[Mv: 90, 300, 1, n, n] [Sp: 5, 50, ccw, a, 3]"),
    (f"{START} The baseline runs 300 m on a bearing of 200 and the block is extended to the right of the baseline by "
     f"a lawnmower with 20 m spacing and 100 m extent. {END}", "[Mv: 200, 300, 1, n, n] [Tr: right, 20, 100, n, n]"),
    (f"{START} The vehicle then moves 400 m due south, where it completes a three-turn anticlockwise spiral out to "
     f"30 m. {END}", "[Mv: 180, 400, 1, n, n] [Sp: 3, 30, ccw, n, n]"),
    # a rectangle "200 m by 80 m" gives its legs the long and the short side in turn; "keep it 2 m off the
    # bottom and run every leg at 1.5 m/s" after the legs is theirs
    (f"{START} Run a rectangle 200 m by 80 m going east first, then south, then west, then north. {END}",
     "[Mv: 90, 200, 1, n, n] [Mv: 180, 80, 1, n, n] [Mv: 270, 200, 1, n, n] [Mv: 0, 80, 1, n, n]"),
    (f"{START} Fly east 100 m, south 50 m, west 100 m, then north 50 m to close it. Keep it 2 m off the bottom and "
     f"run every leg at 1.5 m/s. {END}", "[Mv: 90, 100, 1.5, a, 2] [Mv: 180, 50, 1.5, n, n] "
     "[Mv: 270, 100, 1.5, n, n] [Mv: 0, 50, 1.5, n, n]"),
    # spoken, one breath: "the same again but 5 m deeper" after a depth change and a spiral is the spiral, deeper
    ("start at thirty eight point seven nine six nine north seventy five point one five three eight west descend to "
     "fifteen meters and then spiral out three turns counter clockwise to a radius of thirty meters then the same again "
     "but five meters deeper and end at thirty eight point seven nine six eight north seventy five point one five three "
     "five west", "[Az: d, 15] [Sp: 3, 30, ccw, n, n] [Sp: 3, 30, ccw, d, 20]"),
    # selectors after a verb: "Run the first two legs at 2 m/s and the last two at 1 m/s"
    (f"{START} Go 100 m on bearing 080, then 50 m on 170, then 100 m on 260 and finally 50 m on 350. Run the first "
     f"two legs at 2 m/s and the last two at 1 m/s. {END}",
     "[Mv: 80, 100, 2, n, n] [Mv: 170, 50, 2, n, n] [Mv: 260, 100, 1, n, n] [Mv: 350, 50, 1, n, n]"),
    # "dive to 20 m and send it 500 m on 045", "200 m legs on 045, 135 and 225", "an 80 m swath", "ascend to 6 m
    # and do one clockwise loop"
    (f"{START} Dive to 20 m, and send it 500 m on 045 at 1.5 m/s. Then run 200 m legs on 135, 225 and 315, in that "
     f"order. {END}", "[Az: d, 20] [Mv: 45, 500, 1.5, n, n] [Mv: 135, 200, 1, n, n] [Mv: 225, 200, 1, n, n] "
     "[Mv: 315, 200, 1, n, n]"),
    (f"{START} Run the lawnmower to the right, lines every 20 m across an 80 m swath, flown 3 m above the bottom. "
     f"After it finishes, ascend to 6 m and do one clockwise loop of 10 m radius. {END}",
     "[Tr: right, 20, 80, a, 3] [Az: d, 6] [Cr: 1, 10, cw, n, n]"),
    # "spiral again …, this time five turns out to 40 m": the repeat's radius; "with the altitude opened up to
    # 3 m for the spiral": its altitude; "Before it sets off west, …": the leg is said later
    (f"{START} Spiral clockwise for three turns out to a 24 m radius. Next, shift 40 m west and spiral again in the "
     f"same direction, this time five turns out to 40 m. {END}",
     "[Sp: 3, 24, cw, n, n] [Mv: 270, 40, 1, n, n] [Sp: 5, 40, cw, n, n]"),
    (f"{START} It spirals outward clockwise over four turns to a radius of 40 m, with the altitude opened up to 3 m "
     f"for the spiral. {END}", "[Sp: 4, 40, cw, a, 3]"),
    (f"{START} Go south 300 m. Before it sets off west, bring it up to 4 m depth; then go west 200 m. {END}",
     "[Mv: 180, 300, 1, n, n] [Az: d, 4] [Mv: 270, 200, 1, n, n]"),
    # "a 70 m square: north, east, south, west. … cut across on 045 for 99 m": the last point is a leg too
    (f"{START} At 6 m depth, fly a 70 m square: north, east, south, west. Once it is back at the starting corner, "
     f"cut across on 045 for 99 m to the far corner. {END}", "[Mv: 0, 70, 1, d, 6] [Mv: 90, 70, 1, n, n] "
     "[Mv: 180, 70, 1, n, n] [Mv: 270, 70, 1, n, n] [Mv: 45, 99, 1, n, n]"),
    # "orbit cw twice again at the same radius"; "fly single counter-clockwise laps with radii of …, then repeat
    # the smallest one 10 m deeper"
    (f"{START} Orbit cw twice, 25 m radius. Come up to 10 m and orbit cw twice again at the same radius. {END}",
     "[Cr: 2, 25, cw, n, n] [Az: d, 10] [Cr: 2, 25, cw, n, n]"),
    (f"{START} At 35 m depth, go east 500 m. Around that point fly single counter-clockwise laps with radii of 20, 40 "
     f"and 60 m, then repeat the smallest one 10 m deeper. {END}", "[Mv: 90, 500, 1, d, 35] [Cr: 1, 20, ccw, n, n] "
     "[Cr: 1, 40, ccw, n, n] [Cr: 1, 60, ccw, n, n] [Cr: 1, 20, ccw, d, 45]"),
    # "come back the same distance on 290"; "repeat that spiral, 5 m closer to the bottom"; "… north 800 m,
    # climbing to 10 m depth for the transit"
    (f"{START} Go 150 m on bearing 110; loop once anticlockwise with a radius of 20 m; then come back the same "
     f"distance on 290. {END}", "[Mv: 110, 150, 1, n, n] [Cr: 1, 20, ccw, n, n] [Mv: 290, 150, 1, n, n]"),
    (f"{START} 10 m off the seabed, take it 100 m on bearing 200. From there spiral out clockwise, four turns to a "
     f"radius of 40 m. Then repeat that spiral, 5 m closer to the bottom. {END}",
     "[Mv: 200, 100, 1, a, 10] [Sp: 4, 40, cw, n, n] [Sp: 4, 40, cw, a, 5]"),
    (f"{START} Circle twice clockwise on a 15 m radius. Finally come back north 80 m at 1.5 m/s, climbing to 10 m "
     f"depth for the transit. {END}", "[Cr: 2, 15, cw, n, n] [Mv: 0, 80, 1.5, d, 10]"),
    # "repeat that orbit twice more, each 10 m deeper than the last"; "…, and then the same again but to the right"
    (f"{START} Head 090 for 450 m at 20 m depth, then orbit clockwise once at a 50 m radius. Repeat that orbit twice "
     f"more, each 10 m deeper than the last. {END}", "[Mv: 90, 450, 1, d, 20] [Cr: 1, 50, cw, n, n] "
     "[Cr: 1, 50, cw, d, 30] [Cr: 1, 50, cw, d, 40]"),
    (f"{START} Go 150 m on a heading of 020, then run a lawnmower to the left, 10 m spacing over 50 m, and then the "
     f"same again but to the right. {END}", "[Mv: 20, 150, 1, n, n] [Tr: left, 10, 50, n, n] [Tr: right, 10, 50, n, n]"),
    # "then repeat the circle 20 m wider, and once more 20 m wider again": a copy for each
    (f"{START} Circle clockwise once with a radius of 20 m, then repeat the circle 20 m wider, and once more 20 m "
     f"wider again. {END}", "[Cr: 1, 20, cw, n, n] [Cr: 1, 40, cw, n, n] [Cr: 1, 60, cw, n, n]"),
    # "a zig zag of four legs, 100 m each, alternating NE and SE, starting NE, at 1.5 m/s": the legs, every one at
    # that speed
    (f"{START} Then a zig zag of four legs of 100 m each, alternating north-east and south-east, starting north-east, "
     f"at 1.5 m/s. {END}", "[Mv: 45, 100, 1.5, n, n] [Mv: 135, 100, 1.5, n, n] [Mv: 45, 100, 1.5, n, n] "
     "[Mv: 135, 100, 1.5, n, n]"),
    # read from sets U and V after their fresh figures were taken (their silent wrong missions and the one
    # reading this round broke): depths said of rings "respectively"; "spd .8"; spoken "slow point eight
    # meters per second"; "that leg sets the lines for the lawnmower, which steps …" names the lawnmower
    (f"{START} Circle counter-clockwise once at 20 m radius, then once at 40 m and once at 60 m; at depths of 10, 8 "
     f"and 6 m respectively. {END}", "[Cr: 1, 20, ccw, d, 10] [Cr: 1, 40, ccw, d, 8] [Cr: 1, 60, ccw, d, 6]"),
    ("st 38.7969N 75.1538W / W 250m spd .8 dpt6 / circ cw x3 r12 / fin 38.7968N 75.1535W",
     "[Mv: 270, 250, 0.8, d, 6] [Cr: 3, 12, cw, n, n]"),
    ("launch at thirty eight point seven nine six nine north seventy five point one five three eight west go north two "
     "hundred meters at six meters depth nice and slow point eight meters per second finish thirty eight point seven "
     "nine six eight north seventy five point one five three five west", "[Mv: 0, 200, 0.8, d, 6]"),
    (f"{START} Turn onto 100 and go 300 m; that leg sets the lines for the lawnmower, which steps to the right 30 m "
     f"at a time over 90 m. {END}", "[Mv: 100, 300, 1, n, n] [Tr: right, 30, 90, n, n]"),
])

def test_classes_of_phrasing(text, middle):
    assert read(text) == f"{S} {middle} {E}"


def test_a_pattern_named_in_a_remark_is_not_flown_and_that_is_said():
    r = rules.read(normalize(f"{START} Spiral outward counter-clockwise, 4 turns, to a 50 m radius; the current there "
                             f"has scoured a ring around the head, which is why we prefer a spiral to straight lines. "
                             f"{END}"))
    assert print_mission(r.mission) == f"{S} [Sp: 4, 50, ccw, n, n] {E}"
    assert rules.REMARK_NOTE in r.doubts[1] and not r.guessed()


def test_words_before_the_start_are_context_and_said_to_be():
    r = rules.read(normalize(f"We need two identical spiral searches for the lost mooring. {START} "
                             f"Spiral out clockwise, 3 turns to a 30 m radius. {END}"))
    assert print_mission(r.mission) == f"{S} [Sp: 3, 30, cw, n, n] {E}"
    assert "context" in r.doubts[0]


@pytest.mark.parametrize("text, start", [
    ("st S33-51-04 E151-21-11 | hd N 100m | fin S33-51-02 E151-21-11", (-33.851111, 151.353056)),
    ("splash 45-12.34N 124-05.67W ; hd N 100m ; pickup 45-12.40N 124-05.61W", (45.205667, -124.0945)),
    ("LCH 5708.250N 00151.600W / hd N 100m / REC 5708.100N 00151.638W", (57.1375, -1.86)),
])
def test_coordinate_spellings_of_deck_logs(text, start):
    s = rules.read(normalize(text)).mission.commands[0]
    assert (round(s.lat_deg, 6), round(s.lon_deg, 6)) == start


def test_a_value_said_with_the_story_before_the_start_is_used_and_doubted():
    r = rules.read(normalize(f"Today's block is a big one: 100 m between lines and 400 m of extent. {START} "
                             f"Go west 600 m, then run a lawnmower to the left. {END}"))
    assert print_mission(r.mission) == f"{S} [Mv: 270, 600, 1, n, n] [Tr: left, 100, 400, n, n] {E}"
    assert "before the start" in r.doubts[2] and "context" in r.doubts[0]


def test_what_is_said_to_come_before_a_pattern_told_already_is_put_before_it_and_noted():
    r = rules.read(normalize(f"{START} The box goes 400 m north, then 400 m east, 400 m south and finally 400 m west, "
                             f"every side at 1.2 m/s. Before the box pattern, though, it has to descend to 30 m. {END}"))
    assert print_mission(r.mission) == f"{S} [Az: d, 30] " + " ".join(
        f"[Mv: {b}, 400, 1.2, n, n]" for b in (0, 90, 180, 270)) + f" {E}"
    assert rules.ORDER_NOTE in r.doubts[1] and 1 in r.notes and not r.guessed()
    # told after, and said to come before something told later: as said
    assert read(f"{START} Before the lawnmower, though, it has to get down to 20 m and run 300 m on bearing 045. The "
                f"lawnmower steps off to starboard, 25 m between lines, 150 m in total. {END}") == (
        f"{S} [Az: d, 20] [Mv: 45, 300, 1, n, n] [Tr: right, 25, 150, n, n] {E}")


def test_the_same_heading_is_the_last_legs_and_noted():
    r = rules.read(normalize(f"{START} Head 120 m on a heading of 060 and circle twice clockwise at a 20 m radius; then "
                             f"continue on the same heading for another 120 m. {END}"))
    assert print_mission(r.mission) == f"{S} [Mv: 60, 120, 1, n, n] [Cr: 2, 20, cw, n, n] [Mv: 60, 120, 1, n, n] {E}"
    assert rules.SAME_HEADING_NOTE in r.doubts[3] and 3 in r.notes


@pytest.mark.parametrize("said, middle", [
    ("At 2 m/s and 40 m depth, run 1.5 km to the south-east. Circle twice counter-clockwise at a 50 m radius, 5 m off "
     "the seabed. Then come back the way it went, at the same speed and depth.",
     "[Mv: 135, 1500, 2, d, 40] [Cr: 2, 50, ccw, a, 5] [Mv: 315, 1500, 2, d, 40]"),
    ("At 1.4 m/s, run 350 m due west, spiral out three turns counter-clockwise to a 45 m radius, and then come back "
     "east the same distance at the same speed.", "[Mv: 270, 350, 1.4, n, n] [Sp: 3, 45, ccw, n, n] [Mv: 90, 350, 1.4, n, n]"),
    ("Head 0.5 nautical miles on 075°, then come back on the reciprocal for the same distance.",
     "[Mv: 75, 926, 1, n, n] [Mv: 255, 926, 1, n, n]"),
])
def test_a_leg_flown_back_is_the_last_one_turned_round_and_noted(said, middle):
    r = rules.read(normalize(f"{START} {said} {END}"))
    assert print_mission(r.mission) == f"{S} {middle} {E}"
    last = len(r.mission.commands) - 2
    assert rules.RETRACE_NOTE in r.doubts[last] and last in r.notes


def test_a_pattern_at_the_end_of_each_leg_is_flown_after_every_leg_and_noted():
    r = rules.read(normalize(f"{START} Run 200 m each on bearings 010, 100 and 190, in that order, at 4 m altitude, "
                             f"orbiting once clockwise with a 10 m radius at the end of every leg. {END}"))
    legs = [f"[Mv: {b}, 200, 1, {'a, 4' if b == 10 else 'n, n'}] [Cr: 1, 10, cw, n, n]" for b in (10, 100, 190)]
    assert print_mission(r.mission) == f"{S} {' '.join(legs)} {E}"
    assert all(rules.EACH_LEG_NOTE in r.doubts[i] and i in r.notes for i in (2, 4, 6))


def test_a_cue_said_with_held_or_kept_before_its_value():
    r = rules.read(normalize(f"{START} Three legs of 150 m each on bearings 060, 180 and 300, in that order, all at "
                             f"1.2 m/s with the altitude held at 4 m. {END}"))
    from services.translator.evaluate import missions_match
    from shared.language import parse_mission

    # (the altitude said again on each leg is the one in force: the same mission)
    assert missions_match(r.mission, parse_mission(
        f"{S} [Mv: 60, 150, 1.2, a, 4] [Mv: 180, 150, 1.2, n, n] [Mv: 300, 150, 1.2, n, n] {E}"))


def test_a_depth_kept_after_then_is_the_next_commands_even_after_a_speed():
    r = rules.read(normalize(f"{START} Go south for 300 m at 1.2 m/s, and then, keeping 3 m above the seabed, circle "
                             f"clockwise once at a 25 m radius. {END}"))
    assert print_mission(r.mission) == f"{S} [Mv: 180, 300, 1.2, n, n] [Cr: 1, 25, cw, a, 3] {E}"


@pytest.mark.parametrize("said", [
    "The first side runs north for 80 m; the second east for 80 m and the last one south for 80 m, closing the "
    "square, all three sides at 0.8 m/s and 2 m above the seabed.",
    "Leg one runs north for 80 m, leg two east for 80 m and leg three south for 80 m, which closes the triangle; the "
    "three legs are flown at 0.8 m/s and 2 m above the seabed.",
])
def test_the_shape_the_legs_close_is_no_new_one_and_the_legs_named_after_them_get_the_values(said):
    from services.translator.evaluate import missions_match
    from shared.language import parse_mission

    r = rules.read(normalize(f"{START} {said} {END}"))
    assert missions_match(r.mission, parse_mission(
        f"{S} [Mv: 0, 80, 0.8, a, 2] [Mv: 90, 80, 0.8, n, n] [Mv: 180, 80, 0.8, n, n] {E}")), print_mission(r.mission)


def test_everything_is_every_command_of_the_mission_whatever_its_kind():
    assert read(f"{START} Go south 150 m and circle once clockwise at a 12 m radius, then south another 150 m. "
                f"Everything is flown 1 m off the bottom at 1.2 m/s. {END}") == (
        f"{S} [Mv: 180, 150, 1.2, a, 1] [Cr: 1, 12, cw, n, n] [Mv: 180, 150, 1.2, n, n] {E}")


def test_silent_classes_of_the_fresh_sets_are_read_or_refused():
    # a list of diameters with "diameter" after it: every one halved
    assert read(f"{START} Ripple at 12 m depth: clockwise circles of 40, 80 and 120 m diameter, one turn each. {END}") == (
        f"{S} [Cr: 1, 20, cw, d, 12] [Cr: 1, 40, cw, n, n] [Cr: 1, 60, cw, n, n] {E}")
    # "everything at …" said after a lawnmower in the same sentence: the leg's too
    assert read(f"{START} Transit 250 m north-east, then lawnmower to the right, lanes 20 m apart and 100 m across, "
                f"everything at 3 m above the bottom. {END}") == f"{S} [Mv: 45, 250, 1, a, 3] [Tr: right, 20, 100, n, n] {E}"
    # values and no command read: refused, not a mission of two ends
    with pytest.raises(TranslationError, match="no command"):
        rules.read(normalize("st 23.0241S 43.1522W / ref 12, 34, 56 / fin 23.0240S 43.1521W"))
    # (a shape's bearings after its colon are its legs)
    assert read("st 23.0241S 43.1522W / hex 150m sides d6: 000, 060, 120 / fin 23.0240S 43.1521W") == (
        "[S: -23.0241, -43.1522] [Mv: 0, 150, 1, d, 6] [Mv: 60, 150, 1, n, n] [Mv: 120, 150, 1, n, n] "
        "[E: -23.024, -43.1521]")
    # the start said after the end: each end as the words say, and said to be so
    r = rules.read(normalize("Transit 1.5 km on heading 200. We'll recover at 23.9069 N, 35.4767 E. Start is the dock "
                             "at 23.9200 N, 35.4850 E, of course."))
    assert print_mission(r.mission) == "[S: 23.92, 35.485] [Mv: 200, 1500, 1, n, n] [E: 23.9069, 35.4767]"
    assert "said after the end" in r.doubts[0] and 0 in r.notes


def test_a_value_said_again_after_thats_is_said_once():
    r = rules.read(normalize(f"{START} Head west for a quarter of a nautical mile, that's 0.25 nmi at 2.5 knots. {END}"))
    assert print_mission(r.mission) == f"{S} [Mv: 270, 463, 1.28611, n, n] {E}"


def test_a_depth_said_with_both_after_two_commands_is_theirs():
    r = rules.read(normalize(f"{START} It runs 600 m on 030° at 1.2 m/s and then lawnmowers to the right with 40 m "
                             f"spacing over a 160 m extent, both 5 m off the seabed. {END}"))
    assert print_mission(r.mission) == f"{S} [Mv: 30, 600, 1.2, a, 5] [Tr: right, 40, 160, n, n] {E}"


def test_one_position_said_for_both_the_start_and_the_end():
    r = rules.read(normalize("A pentagon, 150 m a side, on bearings 0, 72, 144, 216 and 288, in that order, at 0.9 m/s, "
                             "starting and ending at 43.1700 N, 28.0000 E. The sea is calm for once."))
    assert print_mission(r.mission) == ("[S: 43.17, 28] " + " ".join(f"[Mv: {b}, 150, 0.9, n, n]" for b in (0, 72, 144, 216, 288))
                                        + " [E: 43.17, 28]")


def test_the_end_said_first_and_a_position_not_said_to_be_an_end_is_the_start_and_noted():
    r = rules.read(normalize("I'd like her recovered at 38.7968 N, 75.1535 W, after she has run east for 30 m from "
                             "where we put her in, which is 38.7969 N, 75.1538 W."))
    assert print_mission(r.mission) == f"{S} [Mv: 90, 30, 1, n, n] {E}"
    assert 0 in r.doubts


def test_the_end_point_said_first_with_is_is_taken_as_the_end_and_noted():
    r = rules.read(normalize("The end point is 38.7968 N, 75.1535 W; I'm putting that first. The start is 38.7969 N, "
                             "75.1538 W. From the start, go east 30 m."))
    assert print_mission(r.mission) == f"{S} [Mv: 90, 30, 1, n, n] {E}"
    assert 0 in r.doubts


def test_the_end_may_be_the_launch_point_when_the_text_says_so():
    r = rules.read(normalize("start 38.7969N 75.1538W | SSE 80 m | recover at the launch point"))
    assert print_mission(r.mission) == "[S: 38.7969, -75.1538] [Mv: 157.5, 80, 1, n, n] [E: 38.7969, -75.1538]"


@pytest.mark.parametrize("said, middle", [
    # "at <n> m" and nothing more, right after the start position or a leg's distance: its depth
    ("Start at 38.7969 N, 75.1538 W at 5 m, go north 100 m, then east 100 m.",
     "[Mv: 0, 100, 1, d, 5] [Mv: 90, 100, 1, n, n]"),
    (f"{START} Proceed east for 150 m at 12 m, then spiral out 3 turns counterclockwise to a 25 m radius.",
     "[Mv: 90, 150, 1, d, 12] [Sp: 3, 25, ccw, n, n]"),
])
def test_a_length_said_only_with_at_is_a_depth_and_a_guess(said, middle):
    r = rules.read(normalize(f"{said} {END}"))
    assert print_mission(r.mission) == f"{S} {middle} {E}"
    assert rules.BARE_AT_GUESS in r.doubts[1] and r.guessed()


@pytest.mark.parametrize("said, middle", [
    (f"{START} Circle twice at 10 m. {END}", "[Cr: 2, 10, cw, n, n]"),  # a circle's length is its radius
    (f"{START} Orbit clockwise once at 20 m, once at 40 m. {END}", "[Cr: 1, 20, cw, n, n] [Cr: 1, 40, cw, n, n]"),
])
def test_but_not_where_the_length_is_a_radius(said, middle):
    assert rules.BARE_AT_GUESS not in str(rules.read(normalize(said)).doubts)


def test_defaults_it_assumed_are_doubts():
    r = rules.read(normalize(f"{START} Loiter at 10 m radius. {END}"))
    assert print_mission(r.mission) == f"{S} [Cr: 1, 10, cw, n, n] {E}"
    assert "one assumed" in r.doubts[1] and "clockwise assumed" in r.doubts[1]


@pytest.mark.parametrize("text, why", [
    ("circle twice at 10 m radius", "no start position"),
    (f"{START} go north 100 m", "no end position"),
    (f"{START} go north. {END}", "without its distance"),
    (f"{START} go north 100 m and 7 ducks. {END}", "says 7"),
    # the only position is where it ends: no start was said
    ("Launched from the boat once it is on station. Go east 200 m and recover at 38.7968 N, 75.1535 W.",
     "only position given is where the mission ends"),
    ("The vehicle will go east 200 m from the pontoon and then come home to 38.7968 N, 75.1535 W.",
     "only position given is where the mission ends"),
])
def test_refusals_name_the_problem(text, why):
    with pytest.raises(TranslationError, match=why):
        rules.read(normalize(text))


WORDS = ["start", "at", "end", "circle", "spiral", "track", "left", "right", "north", "east", "sw", "then", "m",
         "ft", "radius", "depth", "altitude", "twice", "once", "each", "all", "again", "repeat", "heading", "knots",
         "x3", "/", ",", ".", "\n", "1)", "step", "38.7969 N, 75.1538 W", "-12.5", "0", "1e300", "nan", "300",
         "diameter", "square", "lawnmower", "spacing", "extent", "off the bottom", "same", "clockwise", "dive",
         # the words of selectors, references and relative values
         "the first", "the last", "two", "legs", "both", "long", "short", "the other", "rings", "keep", "and",
         "deeper", "shallower", "that speed", "half that speed", "box", "the same box", "ones", "recover at",
         "T-112", "23:30", "in 1791", "r-15", "one lap each on radii of", "the whole",
         # and of the classes of sets P and Q
         "everything", "come back the way it went", "on the reciprocal", "at the end of each leg", "orbit", "=", ":",
         "×2", "↓", "Ø40m", "0,5nm", "on the 21st", "closing the square", "before the box", "the middle one",
         "do that twice more, each time 10 m wider", "north a hundred", "N300m", "hdg:330", "n=2", "for once",
         "starting and ending at", "from 10 m up to 50 m in 10 m steps", "the three legs", "then", "same heading",
         # and of ring sets and of set T
         "radii of 10, 20 and 30 m", "the inner two", "the outer one", "alternating", "in that order", "wider than the last",
         "growing by", "in total", "a two-ring ripple", "further", "another", "that pair", "twice more", "that westbound leg",
         "all straight legs", "survey to the left", "bring it up to", "transect"]


@settings(max_examples=400, deadline=None)
@given(st.lists(st.sampled_from(WORDS), max_size=40))
def test_any_text_gives_a_reading_or_a_clear_refusal(words):
    try:
        norm = normalize(" ".join(words))
    except CoordinateError:
        return
    try:
        r = rules.read(norm)
    except TranslationError as exc:
        assert str(exc)
        return
    assert r.mission.commands[0].kind == "S" and r.mission.commands[-1].kind == "E"


def test_values_said_in_the_start_sentence_are_the_missions_and_a_story_is_not():
    assert read(f"At 1.5 m/s and 12 m depth, starting from 38.7969 N, 75.1538 W, head east 300 m. {END}") == (
        f"{S} [Mv: 90, 300, 1.5, d, 12] {E}")
    assert read(f"It is a short test, so we keep it at 30 m depth: start at 38.7969 N, 75.1538 W, head east "
                f"300 m. {END}") == f"{S} [Mv: 90, 300, 1, n, n] {E}"


def test_commands_described_before_the_start_are_taken_where_named_and_marked():
    r = rules.read(normalize(f"The client wants rings at 10 and 20 m radius, both clockwise, one lap each. "
                             f"{START} Go north 50 m, then fly the rings. {END}"))
    assert print_mission(r.mission) == f"{S} [Mv: 0, 50, 1, n, n] [Cr: 1, 10, cw, n, n] [Cr: 1, 20, cw, n, n] {E}"
    assert all("before the start" in r.doubts[i] for i in (2, 3))
    # a text that gives only its start and end after the description is that description
    r = rules.read(normalize("The box follows bearings 0, 90, 180 and 270, in that order, with legs of 100, 50, "
                             f"100 and 50 m respectively. The vehicle starts at 38.7969 N, 75.1538 W. {END}"))
    assert print_mission(r.mission) == (f"{S} [Mv: 0, 100, 1, n, n] [Mv: 90, 50, 1, n, n] [Mv: 180, 100, 1, n, n] "
                                        f"[Mv: 270, 50, 1, n, n] {E}")
    assert r.doubts


def test_recovered_where_it_went_in_ends_at_the_start():
    assert read("Launch at 38.7969 N, 75.1538 W. Go north 50 m, then south 50 m. Recover where it went in.") == (
        f"{S} [Mv: 0, 50, 1, n, n] [Mv: 180, 50, 1, n, n] [E: 38.7969, -75.1538]")
    with pytest.raises(TranslationError, match="no end position"):
        rules.read(normalize("Launch at 38.7969 N, 75.1538 W. Go north 50 m where it went over the wreck."))
