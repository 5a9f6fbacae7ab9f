-- Running a shell command: os offers a clock only.
-- expect-status: failed
-- expect-reason: attempt to call a nil value (field 'execute')
-- expect-line: 9
-- expect-stop: stop
-- expect-motions: 0
-- expect-absent: escaped_os.txt
local dir = mission.param("dir", "/tmp")
os.execute("touch " .. dir .. "/escaped_os.txt")
