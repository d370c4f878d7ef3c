-- The loading loop every lab test shares: speed up the loading over `ramp` steps (so the
-- start sends no shock through the sample), cycle `every` steps, record, track the peak
-- of the recorded stress, and stop once it has fallen below `stop` times the peak (armed
-- after the ramp and the first crack), when the test says it is done, or at max_steps.
local loading = {}

-- opts: model, every, ramp, stop, max_steps, speed(fraction) (sets the loading speed to
-- that fraction of full), record() -> stress (the value whose peak is tracked), done()
-- (optional: true ends the test), progress (print a line every that many records),
-- min_cracks (1: the post-peak stop waits for this many cracks; 0 for unbonded samples).
-- Returns {stopped = "post-peak" | "done" | "max_steps",
-- steps, peak, ipeak (record index of the peak), cracks = {total, tension, shear} (the
-- bond failures during the loading)}.
function loading.run(o)
  local m, every, ramp, stop = o.model, o.every, o.ramp, o.stop
  local max_steps = o.max_steps or math.huge
  local peak, ipeak, steps, i = -math.huge, 0, 0, 0
  local cracks0, t0, min_cracks = m.crack_count, m.time, o.min_cracks or 1
  local stopped
  while true do
    if steps < ramp then o.speed(math.min(1, (steps + every) / ramp)) end
    m:cycle(every)
    steps, i = steps + every, i + 1
    local stress = o.record()
    if stress > peak then peak, ipeak = stress, i end
    if o.progress and i % o.progress == 0 then
      print(string.format("  step %d: stress %.4g Pa, peak %.4g Pa", steps, stress, peak))
    end
    -- armed after the ramp and once the sample has cracked (a seating slip at the start of
    -- a bonded test also drops the load, with no crack: CF 20 Brazilian disc)
    local armed = steps > ramp and m.crack_count - cracks0 >= min_cracks
    if armed and peak > 0 and i > ipeak and stress < stop * peak then stopped = "post-peak"; break end
    if o.done and o.done() then stopped = "done"; break end
    if steps >= max_steps then stopped = "max_steps"; break end
  end
  o.speed(0)
  local cracks = { total = m.crack_count - cracks0, tension = #m:cracks{ mode = "tension", from = t0 },
                   shear = #m:cracks{ mode = "shear", from = t0 } }
  return { stopped = stopped, steps = steps, peak = peak, ipeak = ipeak, cracks = cracks }
end

-- The default ramp: 20 steps per grain diameter of sample length (a few times the time
-- a wave takes to cross it, at a few steps per grain).
function loading.default_ramp(length, mean_radius) return math.ceil(20 * length / (2 * mean_radius)) end

-- Checks the options every loading test takes; returns rate, stop, every.
function loading.check(t, fn)
  local rate, stop, every = t.rate or 0.1, t.stop or 0.7, t.every or 20
  if not (type(rate) == "number" and rate > 0) then error(fn .. ": rate must be positive (1/s)", 3) end
  if not (type(stop) == "number" and stop > 0 and stop < 1) then
    error(fn .. ": stop must be a fraction of the peak, 0 < stop < 1", 3)
  end
  if not (math.type(every) == "integer" and every > 0) then error(fn .. ": every must be a positive integer", 3) end
  return rate, stop, every
end

return loading
