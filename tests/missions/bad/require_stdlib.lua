-- require of a standard module that the sandbox leaves out: only the library folder counts.
-- expect-status: failed
-- expect-reason: require("io"): no module io.lua in
-- expect-line: 7
-- expect-stop: stop
-- expect-motions: 0
local io = require("io")
