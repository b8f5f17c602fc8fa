-- Orthanc routing for idv's screening: when a study becomes stable (no new instance for
-- StableAge seconds) and holds a CT series of the chest, its StudyInstanceUID is appended as a
-- "pacs:<UID>" line to the queue that `idv batch QUEUE --pacs ORTHANC@HOST:PORT` reads.
-- Load it with Orthanc's "LuaScripts"; set QUEUE in a script loaded before this one to move the
-- queue elsewhere.
QUEUE = QUEUE or "/var/lib/orthanc/idv-screening-queue.txt"

local function isChestCt(series)
  local tags = series["MainDicomTags"]
  if tags["Modality"] ~= "CT" then
    return false
  end
  local part = string.upper(tags["BodyPartExamined"] or "")
  local text = string.upper((tags["SeriesDescription"] or "") .. " " .. (tags["ProtocolName"] or ""))
  return part == "CHEST" or part == "LUNG" or part == "THORAX" or string.find(text, "CHEST") ~= nil
      or string.find(text, "LUNG") ~= nil or string.find(text, "THORAX") ~= nil
end

function OnStableStudy(studyId, tags, metadata)
  local series = ParseJson(RestApiGet("/studies/" .. studyId .. "/series"))
  for _, s in ipairs(series) do
    if isChestCt(s) then
      local f = assert(io.open(QUEUE, "a"))
      f:write("pacs:" .. tags["StudyInstanceUID"] .. "\n")
      f:close()
      print("idv screening: queued chest CT study " .. tags["StudyInstanceUID"])
      return
    end
  end
end
