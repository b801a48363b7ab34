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
    "holding {zv} depth", "at {zv} deep",
]
ALTITUDE_CLAUSE = [
    "at an altitude of {zv}", "{zv} above the seabed", "at {zv} altitude", "{zv} above the bottom",
    "keeping {zv} off the bottom", "at {zv} above the seafloor", "with an altitude of {zv}",
    "at altitude {zv}", "holding {zv} above the seabed",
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
