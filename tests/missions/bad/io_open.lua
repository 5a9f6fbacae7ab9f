-- Writing a file: there is no io library.
-- expect-status: failed
-- expect-reason: attempt to index a nil value (global 'io')
-- expect-line: 9
-- expect-stop: stop
-- expect-motions: 0
-- expect-absent: escaped_io.txt
local dir = mission.param("dir", "/tmp")
local f = io.open(dir .. "/escaped_io.txt", "w")
f:write("out of the sandbox")
