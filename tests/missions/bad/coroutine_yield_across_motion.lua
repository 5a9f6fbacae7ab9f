-- A motion inside a coroutine of the mission's own, resumed after a yield.
-- expect-status: failed
-- expect-reason: eel.turn: motions run in the mission body only
-- expect-line: 9
-- expect-stop: stop
-- expect-motions: 1
local co = coroutine.wrap(function()
  coroutine.yield("first")
  eel.turn{angle = 1}
end)
eel.forward{distance = 1}
co()
co()
