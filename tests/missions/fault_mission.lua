-- A mission that meets a drive fault (the simulated driver's joint 2 faults 4 s in): the
-- forward fails, the mission ends failed, its on_abort handler runs and the drives are left
-- stopped. Run by tests/missions/fault_mission_test.sh.
mission.on_abort(function(reason)
  log.warn("on_abort ran: " .. reason)
end)

eel.forward{distance = 3.0}
eel.turn{angle = 1.0}
