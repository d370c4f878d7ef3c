-- talus.lab: the virtual laboratory of thesis chapter 4. The analysis formulas and fits
-- (lab/analysis.lua) and the tests that produce the curves they read: lab.ucs,
-- lab.triaxial (with a flexible membrane), lab.brazilian, lab.direct_tension, and
-- lab.quasi_static to check a test's rate; lab.kept keeps a finished test's result for a
-- study that resumes (lab/checkpoint.lua).
local lab = {}
for k, v in pairs(require "talus.lab.analysis") do lab[k] = v end
lab.ucs = require("talus.lab.ucs").run
lab.brazilian = require("talus.lab.brazilian").run
lab.direct_tension = require("talus.lab.tension").run
lab.quasi_static = require "talus.lab.quasi_static"
lab.triaxial = require("talus.lab.triaxial").run
lab.envelope = require "talus.lab.envelope"
lab.kept = require("talus.lab.checkpoint").kept
return lab
