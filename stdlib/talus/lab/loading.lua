-- The loading loop every lab test shares: speed up the loading over `ramp` steps (so the
-- start sends no shock through the sample), cycle `every` steps, record, track the peak
-- of the recorded stress, and stop once it has fallen below `stop` times the peak (armed
-- after the ramp and the first crack), when the test says it is done, or at max_steps.
-- With a checkpoint it saves the model and the progress every so often and picks up from
-- the last save when run again (talus.lab.checkpoint).
local loading = {}

local EVERY, STOP, RATE = 20, 0.7, 0.1  -- defaults: steps between records, post-peak fraction, 1/s

-- opts: model, test (the test's options, checked by loading.check: every, stop,
-- max_steps, progress (print a line every that many records), min_cracks (1: the
-- post-peak stop waits for this many cracks; 0 for unbonded samples), ramp (default:
-- loading.default_ramp of the geometry)), geometry (platens.geometry), speed(fraction)
-- (sets the loading speed to that fraction of full), record() -> stress (the value
-- whose peak is tracked), done() (optional: true ends the test), fn (the test's name, for
-- messages), checkpoint (from talus.lab.checkpoint.open, or nil), progress() -> table
-- and resume(table) (what the test needs saved in the checkpoint besides the model, and
-- how it takes that back; needed with a checkpoint).
-- Returns {stopped = "post-peak" | "done" | "max_steps",
-- steps, peak, ipeak (record index of the peak), cracks = {total, tension, shear} (the
-- bond failures during the loading)}.
function loading.run(o)
  local m, t, g = o.model, o.test, o.geometry
  local every, stop = t.every or EVERY, t.stop or STOP
  local ramp = t.ramp or loading.default_ramp(g.length, g.mean_radius)
  local max_steps = t.max_steps or math.huge
  local peak, ipeak, steps, i = -math.huge, 0, 0, 0
  local cracks0, t0, min_cracks = m.crack_count, m.time, t.min_cracks or 1
  local stopped
  local ck = o.checkpoint
  local saved = ck and ck:resume()
  if saved then
    peak, ipeak, steps, i = saved.peak, saved.ipeak, saved.steps, saved.i
    cracks0, t0 = saved.cracks0, saved.t0
    o.resume(saved.test)
  end
  while true do
    if steps < ramp then o.speed(math.min(1, (steps + every) / ramp)) end
    m:cycle(every)
    steps, i = steps + every, i + 1
    local stress = o.record()
    if stress > peak then peak, ipeak = stress, i end
    if t.progress and i % t.progress == 0 then
      print(string.format("  step %d: stress %.4g Pa, peak %.4g Pa", steps, stress, peak))
    end
    -- armed after the ramp and once the sample has cracked (a seating slip at the start of
    -- a bonded test also drops the load, with no crack: CF 20 Brazilian disc)
    local armed = steps > ramp and m.crack_count - cracks0 >= min_cracks
    if armed and peak > 0 and i > ipeak and stress < stop * peak then stopped = "post-peak"; break end
    if o.done and o.done() then stopped = "done"; break end
    if steps >= max_steps then stopped = "max_steps"; break end
    if ck then
      ck:maybe_save{ peak = peak, ipeak = ipeak, steps = steps, i = i, cracks0 = cracks0, t0 = t0, test = o.progress() }
    end
  end
  if ck then ck:finish() end
  o.speed(0)
  local cracks = { total = m.crack_count - cracks0, tension = #m:cracks{ mode = "tension", from = t0 },
                   shear = #m:cracks{ mode = "shear", from = t0 } }
  return { stopped = stopped, steps = steps, peak = peak, ipeak = ipeak, cracks = cracks }
end

-- The default ramp: 20 steps per grain diameter of sample length (a few times the time
-- a wave takes to cross it, at a few steps per grain).
function loading.default_ramp(length, mean_radius) return math.ceil(20 * length / (2 * mean_radius)) end

-- Checks the options every loading test takes (those loading.run reads, and the rate);
-- returns the rate.
function loading.check(t, fn)
  local rate, stop, every = t.rate or RATE, t.stop or STOP, t.every or EVERY
  if not (type(rate) == "number" and rate > 0) then error(fn .. ": rate must be positive (1/s)", 3) end
  if not (type(stop) == "number" and stop > 0 and stop < 1) then
    error(fn .. ": stop must be a fraction of the peak, 0 < stop < 1", 3)
  end
  if not (math.type(every) == "integer" and every > 0) then error(fn .. ": every must be a positive integer", 3) end
  return rate
end

return loading
