# Until the bus services land (issue 4) the stack is the planner's sample run; each service's
# command is the same one the plain-process launcher runs.
name: word2wave
services:
  planner:
    build: .
    command: ["run", "--out", "/data/sample-mission.geojson"]
    volumes:
      - plans:/data
volumes:
  plans: {}
