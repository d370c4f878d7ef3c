-- Callbacks: m:every at its steps and points, m:remove_callback, contact events with
-- the right pieces and steps, and an error inside a callback.
local talus = require "talus"
local test = require "talus.test"

local out_dir = test.out_dir

local function list(t) return "{" .. table.concat(t, ", ") .. "}" end
local function same_list(a, b, what) test.equal(list(a), list(b), what) end

test.case("every(n) fires at steps n, 2n, ... and remove_callback stops it", function()
  local m = talus.model{timestep = 1e-3}
  m:ball{pos = {0, 0, 0}, radius = 0.01}
  local after, before, times = {}, {}, {}
  local h7 = m:every(7, function(x) after[#after + 1] = x.step; times[#times + 1] = x.time end)
  m:every(5, function(x) before[#before + 1] = x.step end, "before")
  m:cycle(30)
  same_list(after, {7, 14, 21, 28}, "after, every 7")
  same_list(before, {5, 10, 15, 20, 25, 30}, "before, every 5")
  for i, t in ipairs(times) do test.near(t, after[i] * 1e-3, 1e-12, "model time in the callback") end
  m:remove_callback(h7)
  m:cycle(20)
  same_list(after, {7, 14, 21, 28}, "after removal")
  same_list(before, {5, 10, 15, 20, 25, 30, 35, 40, 45, 50}, "the other callback goes on")
  -- Steps are counted from the model's start, not from each cycle call.
  local seen = {}
  m:every(4, function(x) seen[#seen + 1] = x.step end)
  m:cycle(3)
  m:cycle(10)
  same_list(seen, {52, 56, 60}, "every 4 across cycle calls")
end)

test.case("'before' sees the previous step's forces, 'after' the current ones", function()
  -- A ball falls onto a stiff floor: its contact force changes every step.
  local m = talus.model{gravity = {0, 0, -9.81}, timestep = 1e-5}
  m:wall_plane{name = "floor", normal = {0, 0, 1}, size = 1}
  m:contact_model{model = "linear", kn = 1e4}
  local b = m:ball{pos = {0, 0, 0.01 - 1e-5}, radius = 0.01, density = 2000}
  local fb, fa, pb = {}, {}, {}
  m:every(1, function(x) fb[x.step] = b.force.z; pb[x.step] = b.pos.z end, "before")
  m:every(1, function(x) fa[x.step] = b.force.z end, "after")
  m:update_forces()  -- the forces the first step starts from
  local f, p = {[0] = b.force.z}, {}
  test.near(f[0], 1e4 * 1e-5, 1e-9, "initial force: kn times the overlap")
  for s = 1, 50 do
    m:cycle(1)
    f[s], p[s] = b.force.z, b.pos.z
  end
  local changed = 0
  for s = 1, 50 do
    test.equal(fa[s], f[s], "after: force of step " .. s)
    test.equal(fb[s], f[s - 1], "before: force of step " .. (s - 1))
    test.equal(pb[s], p[s], "before: positions already moved at step " .. s)
    if f[s] ~= f[s - 1] then changed = changed + 1 end
  end
  test.equal(changed, 50, "the force changed every step")
  -- The ball overlaps the floor by 1e-5 at the start: kn * overlap at the first step.
  test.near(f[1], 1e4 * (1e-5 + (0.01 - 1e-5 - p[1])), 1e-9, "force from the overlap")
end)

test.case("contact events: created, deleted with ball and wall ids and steps", function()
  -- Two balls dropped just above a floor bounce elastically: one contact each, created
  -- at the first step the ball overlaps and deleted at the first step it is clear.
  local R = 0.01
  local m = talus.model{gravity = {0, 0, -9.81}, timestep = 1e-5}
  local floor = m:wall_plane{name = "floor", normal = {0, 0, 1}, size = 1}
  m:contact_model{model = "linear", kn = 1e4, ks = 1e4, fric = 0.3}
  local a = m:ball{pos = {0.1, 0.1, R + 1e-4}, radius = R, density = 2000}
  local b = m:ball{pos = {-0.2, 0.1, R + 2e-4}, radius = R, density = 2000}
  local gap = {}  -- gap[id][step], recorded after each step's forces
  gap[a.id], gap[b.id] = {}, {}
  m:every(1, function(x) gap[a.id][x.step] = a.pos.z - R; gap[b.id][x.step] = b.pos.z - R end)
  local created, deleted = {}, {}
  m:on("contact_created", function(ev)
    test.equal(ev.event, "contact_created")
    test.equal(ev.step, m.step, "event step is the model step")
    created[#created + 1] = ev
  end)
  m:on("contact_deleted", function(ev) deleted[#deleted + 1] = ev end)
  m:cycle(1200)  -- 12 ms: each ball bounces once (the contact lasts about 2.9 ms)
  test.equal(#created, 2, "created events")
  test.equal(#deleted, 2, "deleted events")
  for _, ev in ipairs(created) do
    test.equal(ev.type, "ball-facet")
    test.equal(ev.wall, floor.id, "wall id")
    test.equal(ev.ball2, nil, "no second ball")
    test.equal(ev.model, "linear")
    test.is_true(ev.facet == 1 or ev.facet == 2, "facet of the plane")
    local g = gap[ev.ball1]
    test.is_true(g ~= nil, "ball id " .. tostring(ev.ball1))
    test.is_true(g[ev.step] <= 0 and g[ev.step - 1] > 0, "created at the first overlapping step")
  end
  test.is_true(created[1].ball1 ~= created[2].ball1, "one event per ball")
  test.equal(created[1].ball1, a.id, "the lower ball lands first")
  for _, ev in ipairs(deleted) do
    test.equal(ev.event, "contact_deleted")
    test.equal(ev.wall, floor.id, "wall id")
    local g = gap[ev.ball1]
    test.is_true(g[ev.step] > 0 and g[ev.step - 1] <= 0, "deleted at the first clear step")
  end
  -- Deleting a ball in contact deletes its contact: the event comes with the next step.
  m:on("contact_created", nil)
  local n = #deleted
  local victim = m:ball{pos = {0.3, 0, R - 1e-5}, radius = R, density = 2000}  -- touching at once
  m:cycle(1)
  test.equal(m.contact_count, 1, "the new ball touches the floor")
  local c = m:ball{pos = {0.5, 0, 0.5}, radius = R}  -- far away: no contact
  local vid = victim.id
  victim:delete()
  local step = m.step
  m:cycle(1)
  test.equal(#deleted, n + 1, "one more deleted event")
  test.equal(deleted[n + 1].ball1, vid, "deleted ball id")
  test.equal(deleted[n + 1].step, step + 1, "delivered at the next step")
  test.equal(m.contact_count, 0, "no contact left")
  test.is_true(c:exists(), "the other ball lives")
end)

test.case("contact events: ball-ball ids and slip_changed for a ball pushed into sliding", function()
  local R, mu, g = 0.01, 0.4, 9.81
  local m = talus.model{gravity = {0, 0, -g}}
  local floor = m:wall_plane{name = "floor", normal = {0, 0, 1}, size = 10}
  m:contact_model{model = "linear", kn = 1e5, ks = 1e5, fric = mu, dp_nratio = 0.3}
  local b = m:ball{pos = {0, 0, R}, radius = R, density = 2000, fix = "spin", damp = 0.7}
  m:cycle(5000)
  b.damp = 0
  local slips = {}
  m:on("slip_changed", function(ev)
    local c = m:contacts()[1]
    slips[#slips + 1] = {step = ev.step, now = m.step, ball = ev.ball1, wall = ev.wall, slip = c.slip}
  end)
  m:cycle(100)
  test.equal(#slips, 0, "at rest: no slip events")
  local w = b.mass * g
  b.applied_force = {0.3 * mu * w, 0, 0}  -- overshoot to 0.6 mu W at most: sticks
  m:cycle(500)
  test.equal(#slips, 0, "below the friction limit: no slip events")
  b.applied_force = {2 * mu * w, 0, 0}
  m:cycle(500)
  test.equal(#slips, 1, "one slip event when sliding starts")
  local s = slips[1]
  test.equal(s.ball, b.id, "ball id")
  test.equal(s.wall, floor.id, "wall id")
  test.equal(s.slip, 1, "the contact slides at the event")
  test.equal(s.step, s.now, "event step")
  test.is_true(s.step > m.step - 500, "during the push")
  -- Ball-ball: a second ball rolls into the first.
  local created = {}
  m:on("contact_created", function(ev) created[#created + 1] = ev end)
  b.applied_force = {0, 0, 0}
  local c = m:ball{pos = {b.pos.x + 2 * R + 1e-4, 0, b.pos.z}, radius = R, density = 2000, fix = "spin"}
  m:cycle(200)
  local bb
  for _, ev in ipairs(created) do if ev.type == "ball-ball" then bb = ev end end
  test.is_true(bb ~= nil, "a ball-ball contact was created")
  test.equal(bb.wall, nil, "no wall in a ball-ball event")
  test.is_true((bb.ball1 == b.id and bb.ball2 == c.id) or (bb.ball1 == c.id and bb.ball2 == b.id),
    "the two ball ids, got " .. tostring(bb.ball1) .. " and " .. tostring(bb.ball2))
end)

test.case("an error in a callback stops cycle with a traceback; the model still saves and restores", function()
  local dir = out_dir("callbacks")
  local m = talus.model{gravity = {0, 0, -9.81}, timestep = 1e-4}
  local b = m:ball{pos = {0, 0, 1}, radius = 0.01, vel = {0.5, 0, 0}}
  local function fail_at_12(x) if x.step == 12 then error("fuse blown at step " .. x.step) end end
  local line = debug.getinfo(fail_at_12, "S").linedefined
  local h = m:every(1, fail_at_12)
  local ok, msg = pcall(function() m:cycle(20) end)
  test.is_true(not ok, "cycle raised")
  msg = tostring(msg)
  for _, part in ipairs{"error in callback", "fuse blown at step 12", "stack traceback",
                        "test_callbacks.lua:" .. line .. ":"} do
    test.is_true(msg:find(part, 1, true) ~= nil, "message has '" .. part .. "': " .. msg)
  end
  test.equal(m.step, 12, "stopped at the failing step")
  local pos = b.pos
  test.near(pos.x, 0.5 * 12e-4, 1e-12, "the step was completed")
  local path = dir .. "/after_error.h5"
  m:save(path)
  local r = talus.restore(path)
  test.equal(r.step, 12, "restored step")
  test.equal(r.time, m.time, "restored time")
  local rb = r:find_ball(b.id)
  test.is_true(rb.pos == pos and rb.vel == b.vel, "restored ball state")
  -- Callbacks are not saved: the restored model cycles on; both runs agree bit for bit.
  r:cycle(10)
  m:remove_callback(h)
  m:cycle(10)
  test.equal(r.step, 22)
  test.equal(m.step, 22, "the original goes on once the callback is removed")
  test.is_true(rb.pos == b.pos, "same positions after 10 more steps")
  os.remove(path)
end)
