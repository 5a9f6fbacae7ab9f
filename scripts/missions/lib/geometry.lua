-- geometry.lua: planar helpers for missions (load with `local geometry = require("geometry")`).
--
-- Units are SI and the world frame is ROS REP 103: x forward at the start, y to the left,
-- angles in radians, counter-clockwise positive. One eel motion covers at most
-- eel.limits.forward metres (~3 m), eel.limits.turn radians (pi) or eel.limits.parallel
-- metres (~1 m); the helpers below split longer moves into steps the eel can do.

local geometry = {}

--- The angle a wrapped to (-pi, pi].
function geometry.wrap(a)
  a = math.fmod(a + math.pi, 2 * math.pi)
  if a <= 0 then a = a + 2 * math.pi end
  return a - math.pi
end

--- Splits `distance` into equal steps of at most `max_step` (same sign as distance).
--   geometry.legs(7.5, 3) --> {2.5, 2.5, 2.5}
function geometry.legs(distance, max_step)
  assert(type(distance) == "number" and distance == distance, "legs: distance must be a number")
  assert(type(max_step) == "number" and max_step > 0, "legs: max_step must be > 0")
  local n = math.max(1, math.ceil(math.abs(distance) / max_step - 1e-9))
  local out = {}
  for i = 1, n do out[i] = distance / n end
  return out
end

--- Swims `distance` metres straight ahead in as many steps as needed; returns the results.
--   geometry.forward(7.5)            -- three steps of 2.5 m
--   geometry.forward(2, {timeout = 60})
function geometry.forward(distance, options)
  local results = {}
  for _, d in ipairs(geometry.legs(distance, eel.limits.forward)) do
    local args = {distance = d}
    for k, v in pairs(options or {}) do args[k] = v end
    results[#results + 1] = eel.forward(args)
  end
  return results
end

--- Turns by `angle` radians (any size) in steps of at most eel.limits.turn.
function geometry.turn(angle, options)
  local results = {}
  for _, a in ipairs(geometry.legs(angle, eel.limits.turn)) do
    local args = {angle = a}
    for k, v in pairs(options or {}) do args[k] = v end
    results[#results + 1] = eel.turn(args)
  end
  return results
end

--- Distance [m] between two points {x=, y=}.
function geometry.distance(a, b)
  return math.sqrt((b.x - a.x) ^ 2 + (b.y - a.y) ^ 2)
end

--- Bearing [rad] from point a to point b, world frame.
function geometry.bearing(a, b)
  return math.atan(b.y - a.y, b.x - a.x)
end

--- Goes to (x, y) [and heading] with eel.go_to, through waypoints on the straight line so that
--- no leg is longer than eel.limits.forward.
--   geometry.go_to(10, 0, 0)   -- from the origin: four go_to legs of 2.5 m
function geometry.go_to(x, y, heading)
  local here = eel.state()
  local target = {x = x, y = y}
  local legs = geometry.legs(math.max(geometry.distance(here, target), 1e-9), eel.limits.forward)
  local result
  for i = 1, #legs do
    local f = i / #legs
    local args = {x = here.x + f * (x - here.x), y = here.y + f * (y - here.y)}
    if i == #legs then args.heading = heading end
    result = eel.go_to(args)
  end
  return result
end

--- The turn and chord of a circle of `radius` drawn as a regular polygon of `segments` sides:
--- turning by `turn` then swimming `chord` `segments` times (with half a turn first and last)
--- closes the circle. Negative radius = clockwise.
--   local turn, chord = geometry.polygon(1.0, 12)
function geometry.polygon(radius, segments)
  assert(segments >= 3, "polygon: at least 3 segments")
  local turn = 2 * math.pi / segments
  local chord = 2 * math.abs(radius) * math.sin(math.pi / segments)
  if radius < 0 then turn = -turn end
  return turn, chord
end

return geometry
