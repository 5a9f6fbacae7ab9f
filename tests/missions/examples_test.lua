-- The example missions' patterns swum on the simulated eel (anguilla test, each test on a fresh
-- simulated driver), checked against the simulated truth. Bounds: every step ends within
-- 0.5 m / 0.15 rad of its own target (docs/design.md), and a closed figure's error is
-- the sum of its steps' misses, not all in the same direction: 0.6 m for a square's 8 steps.
local geometry = require("geometry")

test("the square closes where it started", function()
  local start = expect.truth()
  for _ = 1, 4 do
    geometry.forward(1.0)
    eel.turn{angle = math.rad(90)}
  end
  local t = expect.truth()
  expect.near(t.x, start.x, 0.6, "x back at the start")
  expect.near(t.y, start.y, 0.6, "y back at the start")
  expect.near(geometry.wrap(t.theta - start.theta), 0, 0.3, "heading back to the start's")
end)

test("go_to reaches a world pose", function()
  local r = eel.go_to{x = -2.0, y = 1.0}
  expect.that(r.ok, "go_to succeeded")
  local t = expect.truth()
  expect.near(t.x, -2.0, 0.5, "x")
  expect.near(t.y, 1.0, 0.5, "y")
end)

test("pcall around a failing motion lets the mission go on", function()
  local ok, err = pcall(eel.forward, {distance = 1.5, timeout = 1.0})
  expect.that(not ok, "a forward with a 1 s timeout fails")
  expect.that(tostring(err):find("timeout") ~= nil, "its error says timeout: " .. tostring(err))
  local before = expect.truth()
  local r = eel.forward{distance = 1.0}
  expect.that(r.ok, "the next forward swims")
  local after = expect.truth()
  expect.that(math.sqrt((after.x - before.x)^2 + (after.y - before.y)^2) > 0.5,
              "and the eel moved")
end)

test("a motion that fails with on_fail = return gives its reason", function()
  local r = eel.turn{angle = math.rad(90), timeout = 2.0, on_fail = "return"}
  expect.that(not r.ok, "the turn timed out")
  expect.that(r.reason:find("timeout") ~= nil, "reason: " .. r.reason)
end)
