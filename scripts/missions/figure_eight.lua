-- figure_eight.lua -- Tutorial 2: curves from straight steps, and reading results.
--
-- Swims a figure eight: a loop to the left, then a loop to the right, each a regular polygon
-- whose corners are eel.turn steps and whose sides are eel.forward steps.
--   anguilla run scripts/missions/figure_eight.lua -p radius=1.2 -p segments=10
--
-- The eel has no "arc" gait: a curve is a chain of turns and short forwards. More segments
-- follow the circle better but take more steps (each forward costs at least one gait period).

local geometry = require("geometry")

local radius = mission.param("radius", 1.0, {min = 0.3, max = 3.0})  -- metres
local segments = mission.param("segments", 8, {min = 4, max = 24})   -- corners per loop

-- One loop: half a corner, then `segments` sides with a full corner between them, and half a
-- corner at the end, so the loop ends where and how it began (heading included).
local function loop(r, name)
  local turn, chord = geometry.polygon(r, segments)
  local energy = 0
  eel.turn{angle = turn / 2}
  for i = 1, segments do
    -- A side longer than eel.limits.forward (big radius, few segments) takes several steps.
    -- Two gait periods per side even when one would do: the second is planned from where the
    -- first really ended, so the closed loop corrects the model's miss (one period cannot; a
    -- short leg right after a turn missed by 0.53 m with one, by under 0.3 m with two).
    for _, result in ipairs(geometry.forward(chord, {periods = 2})) do
      energy = energy + result.energy  -- every result says what the step cost
    end
    eel.turn{angle = (i < segments) and turn or turn / 2}
  end
  log.info(("figure eight: %s loop done, gait energy %.1f"):format(name, energy))
  mission.checkpoint(name .. " loop")
end

loop(radius, "left")    -- positive radius: counter-clockwise
loop(-radius, "right")  -- negative radius: clockwise

local s = eel.state()
log.info(("figure eight: ended at (%.2f, %.2f) m, %.1f deg from the start heading"):format(
  s.x, s.y, math.deg(geometry.wrap(s.theta))))
