-- Peak resident memory of this process (VmHWM, kB), for the benchmarks' bytes per particle.
return function()
  local f = io.open("/proc/self/status")
  if not f then return 0 end
  for line in f:lines() do
    local kb = line:match("^VmHWM:%s+(%d+)")
    if kb then f:close(); return tonumber(kb) end
  end
  f:close()
  return 0
end
