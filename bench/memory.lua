-- Resident memory of this process in kB, for the benchmarks' bytes per particle: the peak
-- (VmHWM, the default) or, with "VmRSS", the current.
return function(field)
  field = field or "VmHWM"
  local f = io.open("/proc/self/status")
  if not f then return 0 end
  for line in f:lines() do
    local kb = line:match("^" .. field .. ":%s+(%d+)")
    if kb then f:close(); return tonumber(kb) end
  end
  f:close()
  return 0
end
