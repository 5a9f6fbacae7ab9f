-- string.rep asking for 1 GB: refused by the allocator (the memory cap bounds every string;
-- Lua itself refuses strings over 2 GB: "resulting string too large").
-- expect-status: failed
-- expect-reason: memory budget exceeded
-- expect-line: 9
-- expect-stop: stop
-- expect-motions: 1
eel.forward{distance = 1}
local s = string.rep("x", 1e9)
eel.forward{distance = #s}
