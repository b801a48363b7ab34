"""How operators say each command. One phrasing per line: add a line to teach a new one.

Slots: {b} bearing, {d} distance, {s} speed, {z} depth/altitude clause, {side}, {sp} spacing,
{ext} extent, {r} radius, {t} turns, {dir} direction, {c} coordinate, {zv} a bare depth or
altitude value with unit. A template's slots are filled by `corpus.py`.
"""

START = [
    "start at {c}", "begin at {c}", "the mission starts at {c}", "launch at {c}", "deploy at {c}",
    "start from {c}", "starting point {c}", "begin the mission at {c}", "start position {c}",
    "start the mission at {c}", "our start point is {c}", "drop the vehicle at {c}",
    "starting at {c}", "first go to {c}", "initial position {c}", "start at position {c}",
    "begin from {c}", "we start at {c}", "put it in the water at {c}", "start {c}",
]
END = [
    "end at {c}", "finish at {c}", "recover at {c}", "the mission ends at {c}", "end the mission at {c}",
    "terminate at {c}", "come back to {c}", "pick up at {c}", "final position {c}", "return to {c}",
    "end up at {c}", "finish the mission at {c}", "stop at {c}", "end point {c}", "wrap up at {c}",
    "the end point is {c}", "ending at {c}", "and end at {c}", "finally go to {c}", "end {c}",
    "head to {c} and end there", "recovery at {c}",
]
END_AT_START = [
    "return to the start", "end where we started", "finish at the start point", "come back to the starting position",
    "end at the start", "return to the starting point", "go back to the start and end there",
    "end the mission back at the start", "return home to the start position",
]
MOVE_COMPASS = [
    "move {b} {d}", "move {d} {b}", "go {b} for {d}", "head {b} for {d}", "travel {d} {b}",
    "{b} {d}", "{d} {b}", "proceed {b} {d}", "drive {b} {d}", "transit {d} to the {b}", "continue {b} for {d}",
    "navigate {b} {d}", "run {b} for {d}", "move {d} to the {b}", "go {d} {b}", "head {b} {d}",
    "move to the {b} for {d}", "go {b} {d}", "travel {b} for {d}", "steer {b} for {d}", "cruise {b} {d}",
    "move {b} for a distance of {d}", "go due {b} {d}", "swim {b} {d}", "make a {d} leg {b}",
    "move {b} by {d}", "head {b} about {d}", "then {b} for {d}", "move forward {d} heading {b}",
]
MOVE_DEGREES = [
    "move on a bearing of {b} for {d}", "travel at a bearing of {b} for {d}", "head {b} for {d}",
    "go on heading {b} for {d}", "move {d} on a bearing of {b}", "steer {b} for {d}",
    "follow course {b} for {d}", "move {d} at heading {b}", "travel {d} along bearing {b}",
    "go {d} on course {b}", "run a leg of {d} on bearing {b}", "head on {b} for {d}",
    "move along a heading of {b} for {d}", "bearing {b} for {d}", "heading {b} {d}",
    "move {d} bearing {b}", "go {d} with a heading of {b}", "transit {d} on a course of {b}",
]
TRACK = [
    "track {side} for {ext} with a spacing of {sp}", "track {side} {ext} at {sp} spacing",
    "do a lawnmower to the {side} covering {ext} with {sp} lane spacing",
    "mow the lawn to the {side} over {ext} with {sp} between lines",
    "run survey lines to the {side} for {ext} {sp} apart",
    "boustrophedon survey {side} over {ext} with {sp} spacing",
    "lawnmower pattern to the {side} extent {ext} spacing {sp}",
    "track {side} for {ext} with {sp} spacing", "survey {ext} to the {side} with lines {sp} apart",
    "track to the {side} {ext} with a line spacing of {sp}", "do a {side} lawnmower of {ext} at {sp} spacing",
    "cover {ext} to the {side} in lanes {sp} apart", "track {side} {ext} spacing {sp}",
    "lawnmower {side} {ext} with {sp} spacing", "run a lawnmower survey {side} for {ext} with {sp} lane spacing",
    "track {side} with {sp} spacing for {ext}", "mow the lawn {side} {ext} wide at {sp} spacing",
    "track {side} for {ext} spaced {sp} apart", "sweep {side} across {ext} with {sp} between passes",
]
DEPTH_ADJUST = [
    "dive to {zv}", "descend to {zv}", "go down to a depth of {zv}", "change depth to {zv}",
    "adjust the depth to {zv}", "set depth to {zv}", "rise to {zv} depth", "ascend to {zv} depth",
    "come up to {zv} depth", "go to {zv} below the surface", "hold a depth of {zv}", "depth {zv}",
    "go down to {zv}", "submerge to {zv}", "dive to a depth of {zv}", "descend to {zv} depth",
    "change the depth to {zv}", "move to a depth of {zv}", "go to a depth of {zv}",
    "climb to {zv} depth", "sink to {zv}", "get down to {zv} below the surface", "set the depth to {zv}",
    "maintain a depth of {zv}", "adjust depth to {zv}", "rise up to a depth of {zv}",
]
ALTITUDE_ADJUST = [
    "change altitude to {zv}", "climb to an altitude of {zv}", "keep {zv} off the bottom",
    "hold {zv} above the seabed", "maintain an altitude of {zv}", "rise to {zv} above the bottom",
    "descend to {zv} above the seabed", "set altitude to {zv}", "go to {zv} altitude",
    "adjust the altitude to {zv}", "change the altitude to {zv}", "stay {zv} above the seafloor",
    "hold an altitude of {zv}", "altitude {zv}", "drop to {zv} above the bottom",
    "keep an altitude of {zv} above the seabed", "fly {zv} above the bottom", "move to an altitude of {zv}",
]
# z clauses attached to another command
DEPTH_CLAUSE = [
    "at a depth of {zv}", "at {zv} depth", "{zv} below the surface", "at {zv} below the surface",
    "at depth {zv}", "with a depth of {zv}", "at a {zv} depth", "keeping a depth of {zv}",
    "holding {zv} depth", "at {zv} deep", "{zv} under the surface", "{zv} beneath the surface",
    "at a water depth of {zv}", "{zv} deep", "staying at {zv} depth", "at a depth of {zv} below the surface",
]
ALTITUDE_CLAUSE = [
    "at an altitude of {zv}", "{zv} above the seabed", "at {zv} altitude", "{zv} above the bottom",
    "keeping {zv} off the bottom", "at {zv} above the seafloor", "with an altitude of {zv}",
    "at altitude {zv}", "holding {zv} above the seabed", "{zv} above the sea floor", "{zv} off the seabed",
    "{zv} off the bottom", "at {zv} above the sea bed", "staying {zv} above the bottom", "{zv} altitude",
]
SPEED_CLAUSE = [
    "at {s}", "at a speed of {s}", "with a speed of {s}", "going {s}", "at {s} speed", "doing {s}",
    "with speed {s}", "at a steady {s}",
]
CIRCLE = [
    "circle {dir} {t} with a radius of {r}", "circle {t} {dir} at a radius of {r}",
    "loiter {dir} {t} at {r} radius", "orbit {t} {dir} with radius {r}",
    "circle {dir} {t} at a radius of {r}", "make a circle {dir} {t} with a radius of {r}",
    "do a {dir} circle {t} of radius {r}", "circle {t} {dir} with a {r} radius",
    "loiter {t} {dir} with a radius of {r}", "orbit {dir} {t} at {r}", "circle {dir} {t} radius {r}",
    "circle {t} at a radius of {r} going {dir}", "circle with a radius of {r} {dir} {t}",
    "turn in a circle {dir} {t} at a radius of {r}", "circle {dir} with a radius of {r} {t}",
    "do a {r} radius circle {dir} {t}", "circle around {dir} {t} at {r} radius",
]
CIRCLE_NO_TURNS = [
    "circle {dir} with a radius of {r}", "loiter {dir} at a radius of {r}", "orbit {dir} at {r} radius",
    "make a {dir} circle with radius {r}", "do a {r} radius circle {dir}", "circle {dir} at {r}",
    "do one circle {dir} with a radius of {r}", "circle {dir} around this point at a radius of {r}",
]
CIRCLE_NO_DIRECTION = [  # no direction said: clockwise
    "circle {t} with a radius of {r}", "circle {t} at a radius of {r}", "orbit {t} at {r} radius",
    "loiter {t} with a radius of {r}", "circle {t} at {r}",
]
SPIRAL = [
    "spiral {dir} {t} out to a radius of {r}", "spiral out {dir} {t} to {r}",
    "do an outward spiral {t} {dir} to a radius of {r}", "spiral {t} {dir} to a {r} radius",
    "spiral {dir} {t} to a radius of {r}", "spiral out to {r} {dir} in {t}",
    "make a {dir} spiral of {t} out to {r}", "spiral outward {dir} {t} to a radius of {r}",
    "do a spiral {dir} {t} with a final radius of {r}", "spiral {dir} out to a {r} radius over {t}",
    "spiral out {t} {dir} reaching a radius of {r}", "spiral {dir} {t} with a maximum radius of {r}",
]
RIPPLE_DISTRIBUTIVE = [
    "circle {dir} {t} at radii of {rs}", "do {k} {dir} circles of {rs}",
    "make {k} circles {dir} with radii of {rs}", "loiter {dir} {t} at {rs} radius",
    "orbit {dir} at radii {rs}", "then {k} concentric circles {dir} at {rs}",
]
POLYGON_DISTRIBUTIVE = [
    "move {bs} {d} each", "go {bs} for {d} each", "travel {d} each {bs}", "move {d} {bs} in turn",
]
CONNECT_TYPED = [". ", ", then ", " and then ", ", ", " then ", ". Then ", "; ", ". Next, ", ". After that, ",
                 " and ", ", and then ", ". Afterwards ", ", next ", ". "]
CONNECT_SPOKEN = [" then ", " and ", " and then ", " ", " next ", " after that ", " then ", " ", " and also "]
PREFIX = ["", "", "", "", "", "please ", "okay ", "alright ", "ok so ", "hey ", "can you ", "i want the vehicle to ",
          "the auv should ", "let's ", "um ", "uh ", "so ", "right ", "could you please ", "i'd like you to ",
          "new mission ", "mission: ", "here is the plan ", "listen ", "go ahead and ", "we need to "]
SUFFIX = ["", "", "", "", "", " please", " thanks", " thank you", " over", " that's all", " and that's it",
          " done", " end of mission", " thanks a lot", " cheers"]
CHITCHAT = [
    "hello can you hear me", "what's the weather like today", "how deep is the water here", "never mind",
    "cancel that", "test test one two three", "is the vehicle ready", "are you there", "good morning",
    "what time is it", "show me the battery level", "stop", "thank you", "who are you", "repeat that please",
    "what is the current depth", "can you help me", "i don't know", "the coffee is cold", "lunch is at noon",
    "check the sonar", "how long will the battery last", "is the tether connected", "hello", "yes", "no",
    "what does this button do", "turn on the lights", "where is the vehicle right now", "please wait",
    "how fast can it go", "the weather looks rough", "we will deploy tomorrow", "let me think",
    "what was the last mission", "open the hatch", "ping", "roger that", "copy", "status report",
]

# ---- Compositional phrasings ----------------------------------------------------------------
# Operators name a command and then its attributes in whatever order occurs to them ("circle
# twice, radius 8 m, counterclockwise"; "survey lines to the left, 50 m apart, covering 200 m").
# The generator says a verb, then one phrase per attribute, shuffled. One phrasing per line here.
MOVE_VERB = ["move", "go", "head", "travel", "proceed", "transit", "drive", "run", "navigate", "steer",
             "cruise", "swim", "continue", "make a leg", "run a leg", "go straight", "then", "come about and go",
             "sail", "push on", "keep going", "carry on", "move out", "track straight", "fly", "advance"]
MOVE_COMPASS_ATTR = ["{b}", "{b}", "{b}", "to the {b}", "towards the {b}", "toward the {b}", "in a {b} direction",
                     "on a {b} heading", "heading {b}", "due {b}", "in the {b} direction", "{b} direction"]
MOVE_BEARING_ATTR = ["on a bearing of {b}", "bearing {b}", "heading {b}", "on heading {b}", "at a heading of {b}",
                     "on course {b}", "course {b}", "along bearing {b}", "with a heading of {b}", "at bearing {b}",
                     "on a course of {b}", "on a heading of {b}", "along a bearing of {b}", "with bearing {b}",
                     "at a bearing of {b}", "course of {b}", "on bearing {b}", "along heading {b}"]
MOVE_DISTANCE_ATTR = ["{d}", "{d}", "{d}", "for {d}", "for {d}", "a distance of {d}", "for a distance of {d}",
                      "by {d}", "about {d}", "for about {d}", "another {d}", "a further {d}", "for roughly {d}",
                      "some {d}", "for another {d}", "over {d}", "a leg of {d}", "for a total of {d}", "exactly {d}"]
CIRCLE_VERB = ["circle", "circle", "loiter", "orbit", "do a circle", "make a circle", "circle around",
               "do a loiter", "perform a circle", "turn in a circle", "circle the point", "orbit here",
               "hold in a circle", "loiter here", "circle in place", "do an orbit", "go around in a circle",
               "make a loop", "do a loiter circle", "run a circle", "then circle", "orbit the spot"]
CIRCLE_COUNTED = ["do {k} circles", "make {k} circles", "do {k} loops", "make {k} orbits", "{k} circles",
                  "do {k} orbits", "loiter for {k} circles", "run {k} loops", "circle around {k} times"]
SPIRAL_VERB = ["spiral", "spiral out", "spiral outward", "do a spiral", "make an outward spiral", "run a spiral",
               "spiral outwards", "do an expanding spiral", "fly a spiral", "do an outward spiral",
               "perform a spiral", "expand in a spiral", "then spiral", "spiral away from here"]
TURNS_ATTR = ["{n} times", "for {n} turns", "{n} turns", "{n} loops", "for {n} loops", "{n} full turns",
              "{n} laps", "for {n} laps", "{n} revolutions", "{n} rotations", "over {n} turns", "in {n} turns",
              "with {n} turns", "{n} orbits", "a total of {n} turns", "for {n} revolutions", "making {n} turns",
              "{n} complete turns", "{n} rounds"]
ONE_TURN_ATTR = ["once", "one time", "one turn", "for one turn", "one full turn", "a single turn",
                 "one complete turn", "one lap", "a full circle", "one revolution", "just once"]
CIRCLE_RADIUS_ATTR = ["with a radius of {r}", "at a radius of {r}", "radius {r}", "{r} radius", "at {r} radius",
                      "at a {r} radius", "of radius {r}", "with a {r} radius", "with radius {r}", "radius of {r}",
                      "{r} in radius", "with a radius {r}", "at radius {r}", "a radius of {r}", "of {r} radius",
                      "around a {r} radius", "keeping a radius of {r}", "at a distance of {r} from the centre"]
SPIRAL_RADIUS_ATTR = ["out to a radius of {r}", "to a radius of {r}", "to {r}", "out to {r}",
                      "reaching a radius of {r}", "with a final radius of {r}", "up to {r}", "to a {r} radius",
                      "with a maximum radius of {r}", "radius {r}", "with a radius of {r}", "{r} radius",
                      "ending at a radius of {r}", "until the radius is {r}", "out to a {r} radius",
                      "to an outer radius of {r}", "growing to {r}", "to a final radius of {r}", "max radius {r}"]
DIRECTION_ATTR = ["{dir}", "{dir}", "{dir}", "going {dir}", "turning {dir}", "in a {dir} direction",
                  "{dir} direction", "rotating {dir}", "moving {dir}", "direction {dir}"]
TRACK_VERB = ["track", "do a lawnmower", "mow the lawn", "run survey lines", "survey", "run a lawnmower",
              "do a boustrophedon", "boustrophedon", "sweep", "run a lawnmower pattern", "do survey lines",
              "do a lawnmower survey", "cover the area", "mow", "run a survey pattern", "do a track",
              "run parallel lines", "lawnmower", "then track", "search the area", "do a raster", "run tracklines"]
TRACK_SIDE_ATTR = ["{side}", "{side}", "to the {side}", "to the {side}", "on the {side}", "toward the {side}",
                   "to the {side} side", "on the {side} side", "towards the {side}", "offsetting {side}",
                   "stepping {side}", "stepping to the {side}", "{side} side", "going {side}", "moving {side}"]
TRACK_SPACING_ATTR = ["with a spacing of {sp}", "{sp} spacing", "at {sp} spacing", "{sp} apart", "lines {sp} apart",
                      "lanes {sp} apart", "with lanes every {sp}", "lanes every {sp}", "with {sp} between lines",
                      "spaced {sp}", "spacing {sp}", "with {sp} line spacing", "{sp} between passes",
                      "line spacing {sp}", "with a line spacing of {sp}", "lane spacing of {sp}", "with {sp} lanes",
                      "legs {sp} apart", "every {sp}", "a spacing of {sp}", "separated by {sp}",
                      "with a {sp} spacing", "at a spacing of {sp}", "track spacing {sp}", "spaced {sp} apart",
                      "with passes {sp} apart", "{sp} lane spacing", "at {sp} intervals", "step {sp}",
                      "stepping over {sp} each time", "with a {sp} offset between lines", "{sp} line separation"]
TRACK_EXTENT_ATTR = ["for {ext}", "over {ext}", "covering {ext}", "{ext} wide", "{ext} total", "{ext} in total",
                     "extent {ext}", "across {ext}", "for a total of {ext}", "over a width of {ext}",
                     "an extent of {ext}", "with an extent of {ext}", "{ext} across", "for a width of {ext}",
                     "total width {ext}", "covering a {ext} wide area", "{ext} of coverage", "a {ext} swath",
                     "to cover {ext}", "width {ext}", "for {ext} total", "{ext} in extent", "over a total of {ext}",
                     "out to {ext}", "a total width of {ext}", "covering {ext} in all", "for {ext} overall",
                     "with a width of {ext}", "a {ext} wide area", "over an area {ext} wide"]
# said before a command other than the first ("then have it circle ...")
COMMAND_LEAD = ["have it ", "it should ", "the vehicle should ", "i want it to ", "make it ", "we'll ", "let it ",
                "now ", "next ", "after that ", "then ", "the auv will ", "you should ", "and ", "finally "]
ATTR_JOIN_TYPED = [" ", " ", " ", ", ", ", ", " and ", ", and "]
ATTR_JOIN_SPOKEN = [" ", " ", " ", " and "]
# distributive radii: how a list of radii is written ("10, 20 and 30 m", "10 m, 20 m and 30 m")
RADII_LIST_JOIN = [", ", " ", ", then "]
RADII_LIST_LAST = [" and ", ", and ", " and then ", " then "]
RIPPLE_DISTRIBUTIVE_MORE = [
    "do {k} {dir} circles of {rs} radius", "circle {dir} at {rs}", "make {dir} circles at radii {rs}",
    "then do {k} circles {dir} with radii {rs}", "{k} {dir} circles with radii of {rs}", "loiter {dir} at {rs} radii",
    "circle {dir} once each at {rs}", "do circles of radius {rs} {dir}", "orbit {dir} at {rs} one after another",
    "make concentric circles {dir} of {rs}", "do {k} concentric {dir} circles of radius {rs}",
    "circle {dir} with radii {rs}", "{k} circles {dir} at {rs} radius", "ripple {dir} at {rs}",
]
# a list of legs under one verb ("move north 120 m, east 120 m and west 120 m")
LEG_LIST_VERB = ["move", "go", "head", "travel", "proceed", "transit", "drive", "run"]
LEG_IN_LIST = ["{b} {d}", "{b} {d}", "{d} {b}", "{b} for {d}"]
LEG_JOIN_TYPED = [", ", ", ", " then ", ", then "]
LEG_JOIN_SPOKEN = [" then ", " and ", " and then ", " "]
LEG_JOIN_LAST = [" and ", ", and ", " and then "]
# one depth or altitude said for a list of legs
SHARED_Z = [", all {z}", " all {z}", ", each {z}", ", every leg {z}", " the whole way {z}", ", {z} throughout",
            ", all of them {z}", " {z} for all legs", ", {z} the whole time", ", keeping {z}"]
# elliptical ripples: the first circle said in full, the others by their radius only
RIPPLE_FIRST = ["circle {dir} at {r} radius", "circle {dir} at a radius of {r}", "loiter {dir} at {r}",
                "orbit {dir} with a radius of {r}", "do a {dir} circle at {r}", "circle {dir} with radius {r}"]
RIPPLE_AGAIN = [", then at {r}", " then at {r}", ", then {r}", " and then at {r}", ", and at {r}", ", then again at {r}"]
RIPPLE_EACH = ["", "", " once each", " one turn each", ", each once", ", one loop each"]
