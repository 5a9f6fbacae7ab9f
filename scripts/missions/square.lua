-- square.lua -- Tutorial 1: a first mission.
--
-- Swims a square and comes back to where it started:
--   anguilla run scripts/missions/square.lua
--   anguilla run scripts/missions/square.lua -p side=1.5 -p laps=2 -p counterclockwise=false
--
-- A mission is plain Lua read top to bottom. Each motion (eel.forward, eel.turn, ...) waits
-- until the eel has finished that step, then returns a result table
--   {ok, reason, position_error, heading_error, periods, energy}.
-- If a motion fails (timeout, a joint fault) it raises an error that ends the mission, unless
-- you pass on_fail = "return" (see slalom.lua) or wrap it in pcall.

-- Helpers live in scripts/missions/lib; require loads only from there.
local geometry = require("geometry")

-- Parameters come first: -p name=value sets them, checked against min/max. A -p name the
-- mission does not declare stops it before anything moves.
local side = mission.param("side", 1.0, {min = 0.2, max = 6.0})  -- metres per side
local laps = mission.param("laps", 1, {min = 1, max = 10})       -- an integer
local ccw = mission.param("counterclockwise", true)              -- a boolean

-- on_abort runs if the mission fails or the operator aborts (Ctrl-C, DDS), just before the
-- robot is brought to a controlled stop. It may log, but not move.
mission.on_abort(function(reason)
  log.warn("square: stopping early: " .. reason)
end)

local quarter = math.rad(90)  -- angles are radians; math.rad converts from degrees
if not ccw then quarter = -quarter end

log.info(("square: %d lap(s) of %.2f m sides"):format(laps, side))
for lap = 1, laps do
  for corner = 1, 4 do
    geometry.forward(side)  -- sides longer than eel.limits.forward (~3 m) take several steps
    eel.turn{angle = quarter}
    mission.checkpoint(("lap %d, corner %d"):format(lap, corner))
  end
end

-- eel.state() is the estimator's view: pose (x, y, theta), momentum p, shape, covariance.
local s = eel.state()
log.info(("square: back at (%.2f, %.2f) m, heading %.1f deg"):format(s.x, s.y, math.deg(s.theta)))
