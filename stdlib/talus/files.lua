-- Output files are written atomically: a temporary file beside the target, then a rename
-- over it, so a reader (or a run stopped half way) never sees half a file.
local files = {}

function files.write_atomic(path, text, who)
  who = who or "talus"
  local tmp = string.format("%s.tmp%d", path, math.floor(os.time() % 100000))
  local f, err = io.open(tmp, "wb")
  if not f then error(who .. ": cannot write " .. tmp .. ": " .. tostring(err), 0) end
  local ok, werr = f:write(text)
  f:close()
  if not ok then os.remove(tmp); error(who .. ": cannot write " .. tmp .. ": " .. tostring(werr), 0) end
  local rok, rerr = os.rename(tmp, path)
  if not rok then os.remove(tmp); error(who .. ": cannot rename " .. tmp .. " to " .. path .. ": " .. tostring(rerr), 0) end
  return path
end

-- A fresh temporary path ending in `suffix` (os.tmpname creates the bare name as an empty
-- file, which is removed so nothing is left behind).
function files.temp_path(suffix)
  local base = os.tmpname()
  os.remove(base)
  return base .. (suffix or "")
end

return files
