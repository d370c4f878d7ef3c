-- Resumable lab tests. A long test (a UCS test on a CF 3 core runs for hours) saves the
-- model and its own progress every so often into one checkpoint file; run again with the
-- same checkpoint path after a stop (a session's end, a power cut), it restores the model
-- in place and goes on from the last save, ending bit-identically to a run that was never
-- stopped. The test's progress (its curves, integrators, peak) travels as text in the
-- model's metadata, so the file is written atomically in one piece by m:save. A finished
-- test removes its checkpoint.
local core = require "talus.core"
local files = require "talus.files"
local sorted_keys = require "talus.keys"

local checkpoint = {}

local KEY = "lab.checkpoint"  -- the metadata entry holding the test's progress

-- Lua source for v (numbers, strings, booleans and tables of them): floats with 17
-- digits, which read back as the same double.
local function dump(v, out)
  local t = type(v)
  if t == "number" then
    if math.type(v) == "integer" then out[#out + 1] = string.format("%d", v)
    elseif v ~= v then out[#out + 1] = "0/0"
    elseif v == math.huge then out[#out + 1] = "1/0"
    elseif v == -math.huge then out[#out + 1] = "-1/0"
    else out[#out + 1] = string.format("%.17g", v) end
  elseif t == "string" then out[#out + 1] = string.format("%q", v)
  elseif t == "boolean" then out[#out + 1] = tostring(v)
  elseif t == "table" then
    out[#out + 1] = "{"
    for i = 1, #v do dump(v[i], out); out[#out + 1] = "," end
    for _, k in ipairs(sorted_keys(v)) do
      out[#out + 1] = "["; dump(k, out); out[#out + 1] = "]="; dump(v[k], out); out[#out + 1] = ","
    end
    out[#out + 1] = "}"
  else
    error("lab checkpoint: cannot save a " .. t, 0)
  end
end

-- v as a Lua literal, and as a chunk returning it
local function literal(v)
  local out = {}
  dump(v, out)
  return table.concat(out)
end
local function serialise(v) return "return " .. literal(v) end

-- The test's identity: a checkpoint is only taken up by the same test on the same
-- sample, as far as these cheap numbers tell (give each test its own path).
local function identity(fn, m)
  return { test = fn, step = m.step, time = m.time, balls = m.ball_count, contacts = m.contact_count,
           cracks = m.crack_count }
end

-- A checkpoint for the test fn on model m, or nil when t.checkpoint is not set. Options
-- read from t: checkpoint (the file's path; ".h5" is added), checkpoint_every (wall-clock
-- seconds between saves, 600; 0 saves after every record). Call it before the test
-- touches the model: a checkpoint left by another test or sample is refused here, with
-- the model as it was. On a resume the test's setup (platens, sensors) is done again
-- and must come out the same, so the test must not depend on anything else.
function checkpoint.open(t, fn, m)
  if t.checkpoint == nil then return nil end
  local path = t.checkpoint
  if type(path) ~= "string" or path == "" then error(fn .. ": checkpoint must be a file path", 3) end
  local every = t.checkpoint_every or 600
  if not (type(every) == "number" and every >= 0) then
    error(fn .. ": checkpoint_every must be a number of seconds >= 0", 3)
  end
  local ck = setmetatable({ path = path .. ".h5", every = every, model = m, fn = fn, id = identity(fn, m) },
                          { __index = checkpoint })
  local f = io.open(ck.path)
  if f then
    f:close()
    local text = core.checkpoint_meta(ck.path)[KEY]
    if not text then error(fn .. ": " .. ck.path .. " is not a lab test checkpoint", 3) end
    local saved = assert(load(text, "=" .. ck.path, "t", {}))()
    for _, k in ipairs(sorted_keys(ck.id)) do
      local v = ck.id[k]
      if saved.id[k] ~= v then
        -- (all the digits: a sample remade by another build of Talus can differ in the last ones)
        error(string.format("%s: checkpoint %s belongs to another test or sample (%s %s there, %s here): remove "
          .. "it or give this test another path", fn, ck.path, k, literal(saved.id[k]), literal(v)), 3)
      end
    end
    ck.saved = saved.progress
  end
  return ck
end

-- Once the test is set up: if there was a checkpoint, restores the model from it in
-- place and returns the progress saved with it; nil otherwise.
function checkpoint:resume()
  self.last = core.clock()
  if not self.saved then return nil end
  self.model:restore(self.path)
  self.model:meta(KEY, nil)
  print(string.format("%s: resumed from %s at step %d", self.fn, self.path, self.model.step))
  local progress = self.saved
  self.saved = nil
  return progress
end

-- Saves when checkpoint_every seconds have passed since the last save (or the start).
-- progress: the table to hand back to the test on a resume.
function checkpoint:maybe_save(progress)
  if core.clock() - self.last < self.every then return end
  local m = self.model
  m:meta(KEY, serialise{ id = self.id, progress = progress })
  m:save(self.path)
  m:meta(KEY, nil)
  self.last = core.clock()
end

-- The test is over: its checkpoint goes.
function checkpoint:finish() os.remove(self.path) end

-- The result of run() (a table of numbers, strings and booleans), kept in the file
-- `path` as Lua text, written atomically, once run() has returned: a later call with the
-- same path reads it back, bit for bit, instead of running again. A study made of
-- several tests (an envelope, a calibration trial) keeps each finished one this way and
-- resumes the unfinished one from its checkpoint.
function checkpoint.kept(path, run)
  local f = io.open(path)
  if f then
    local text = f:read("a")
    f:close()
    return assert(load(text, "=" .. path, "t", {}))()
  end
  local v = run()
  files.write_atomic(path, serialise(v) .. "\n", "lab.checkpoint")
  return v
end

checkpoint.OPTIONS = { "checkpoint", "checkpoint_every" }

-- The option names of a test, with the checkpoint's.
function checkpoint.with_options(list)
  local all = { table.unpack(list) }
  for _, k in ipairs(checkpoint.OPTIONS) do all[#all + 1] = k end
  return all
end

return checkpoint
