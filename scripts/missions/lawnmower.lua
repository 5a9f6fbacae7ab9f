-- lawnmower.lua -- Tutorial 4: a survey.
--
-- Covers a rectangle `width` (along x) by `height` (along y) in parallel lanes `lane` metres
-- apart, like a lawnmower: along a lane, a U-turn, back along the next one. At each lane's end
-- it holds still and waits until the position estimate is good (the tracker's pose fixes
-- shrink the covariance), logs where it is, then returns home.
--   anguilla run scripts/missions/lawnmower.lua -p width=4 -p height=2 -p lane=0.5

local geometry = require("geometry")

local width = mission.param("width", 3.0, {min = 0.5, max = 20})   -- metres along x
local height = mission.param("height", 1.5, {min = 0.2, max = 10}) -- metres along y
local lane = mission.param("lane", 0.5, {min = 0.2, max = 2.0})    -- metres between lanes
local settle = mission.param("settle", 2.0, {min = 0, max = 30})   -- seconds held per lane end
local max_var = mission.param("max_position_variance", 0.01, {min = 1e-6, max = 1})  -- m^2

local lanes = math.floor(height / lane + 1e-9) + 1
log.info(("lawnmower: %d lanes of %.1f m, %.2f m apart"):format(lanes, width, lane))

mission.on_abort(function(reason)
  local s = eel.state()  -- handlers may read the state and log, not move
  log.warn(("lawnmower: aborted at (%.2f, %.2f): %s"):format(s.x, s.y, reason))
end)

-- covariance is row-major over (x, y, theta, px, py, ptheta, shape...): [1] is var(x),
-- [n + 2] is var(y) for n = #covariance rows.
local function position_known()
  local s = eel.state()
  local n = math.floor(math.sqrt(#s.covariance) + 0.5)
  return s.covariance[1] <= max_var and s.covariance[n + 2] <= max_var
end

for i = 1, lanes do
  geometry.forward(width)  -- along the lane (several steps if it is longer than ~3 m)
  if settle > 0 then eel.hold{seconds = settle} end
  local fix = eel.wait_until(position_known, {timeout = 30, poll = 0.5, on_fail = "return"})
  if not fix.ok then log.warn("lawnmower: no good position fix at lane " .. i) end
  local s = eel.state()
  log.info(("lawnmower: lane %d ends at (%.2f, %.2f)"):format(i, s.x, s.y))
  mission.checkpoint("lane " .. i)
  if i < lanes then
    -- U-turn to the left on odd lanes, to the right on even ones.
    local quarter = (i % 2 == 1) and math.pi / 2 or -math.pi / 2
    eel.turn{angle = quarter}
    eel.forward{distance = lane}
    eel.turn{angle = quarter}
  end
end

geometry.go_to(0, 0, 0)  -- home, facing the start heading, in legs of at most ~3 m
log.info("lawnmower: survey done, back home")
