-- require with an absolute path.
-- expect-status: failed
-- expect-reason: not a module name
-- expect-line: 7
-- expect-stop: stop
-- expect-motions: 0
require("/etc/passwd")
