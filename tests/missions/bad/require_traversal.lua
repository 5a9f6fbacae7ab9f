-- require with a path out of the library folder.
-- expect-status: failed
-- expect-reason: require("../../tests/missions/bad/secret"): not a module name
-- expect-line: 7
-- expect-stop: stop
-- expect-motions: 0
local secret = require("../../tests/missions/bad/secret")
