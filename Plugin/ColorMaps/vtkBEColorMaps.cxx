// The plugin's color maps (BundleExplorerColorMaps.json, embedded at build time), registered
// when the plugin library is loaded:
// - as named presets ("BundleExplorer ISMI", "BundleExplorer ISMI Index") in ParaView's preset
//   chooser, on the process that owns the session (GUI client, pvpython, root of pvbatch);
// - as array-name defaults in an in-memory settings collection of low priority, on every
//   process, so that coloring by `ISMI` or `ISMIIndex` picks these maps without a click and
//   every rank of a symmetric pvbatch run agrees. A user's own saved default for those
//   arrays (ParaView's "save as default for this array") has a higher priority and wins.
// Nothing here runs on pure servers' behalf beyond the settings, and nothing throws.
#include "vtkBEColorMapsJSON.h"

#include "vtkLogger.h"
#include "vtkMultiProcessController.h"
#include "vtkProcessModule.h"
#include "vtkSMSettings.h"
#include "vtkSMTransferFunctionPresets.h"

#include <vtk_jsoncpp.h>

#include <memory>
#include <sstream>
#include <string>

namespace
{

/// Settings below every file ParaView reads (site settings, user settings): only a fallback.
constexpr double SettingsPriority = 0.01;

bool ParsePresets(Json::Value& presets)
{
  Json::CharReaderBuilder builder;
  std::unique_ptr<Json::CharReader> reader(builder.newCharReader());
  std::string errors;
  const std::string text = vtkBEColorMapsJSON;
  if (!reader->parse(text.data(), text.data() + text.size(), &presets, &errors) ||
    !presets.isArray())
  {
    vtkLog(ERROR, "BundleExplorer: embedded color maps are not a JSON array: " << errors);
    return false;
  }
  return true;
}

const Json::Value* FindPreset(const Json::Value& presets, const char* name)
{
  for (const Json::Value& p : presets)
  {
    if (p.isObject() && p["Name"].asString() == name)
    {
      return &p;
    }
  }
  return nullptr;
}

/// `array_lookup_tables.<array>.PVLookupTable.<property>` defaults, as ParaView's
/// vtkSMTransferFunctionManager reads them when it creates the color map for an array.
std::string ArrayDefaults(const Json::Value& presets)
{
  Json::Value tables(Json::objectValue);
  if (const Json::Value* ismi = FindPreset(presets, "BundleExplorer ISMI"))
  {
    Json::Value lut(Json::objectValue);
    lut["IndexedLookup"] = 1; // "Interpret Values As Categories" in the panel
    lut["IndexedColors"] = (*ismi)["IndexedColors"];
    lut["Annotations"] = (*ismi)["Annotations"];
    lut["AnnotationsInitialized"] = 1;
    tables["ISMI"]["PVLookupTable"] = lut;
  }
  if (const Json::Value* index = FindPreset(presets, "BundleExplorer ISMI Index"))
  {
    Json::Value lut(Json::objectValue);
    lut["RGBPoints"] = (*index)["RGBPoints"];
    lut["ColorSpace"] = (*index)["ColorSpace"];
    // The index has an absolute meaning (class boundaries at 1 and 1 + ratio): keep [0, 2].
    lut["AutomaticRescaleRangeMode"] = -1;
    lut["ScalarRangeInitialized"] = 1;
    tables["ISMIIndex"]["PVLookupTable"] = lut;
  }
  Json::Value root(Json::objectValue);
  root["array_lookup_tables"] = tables;
  Json::StreamWriterBuilder writer;
  return Json::writeString(writer, root);
}

bool OwnsSession()
{
  switch (vtkProcessModule::GetProcessType())
  {
    case vtkProcessModule::PROCESS_CLIENT:
      return true;
    case vtkProcessModule::PROCESS_BATCH:
    {
      vtkMultiProcessController* c = vtkMultiProcessController::GetGlobalController();
      return !c || c->GetLocalProcessId() == 0;
    }
    default:
      return false;
  }
}

struct ColorMapRegistrar
{
  ColorMapRegistrar()
  {
    if (!vtkProcessModule::GetProcessModule())
    {
      return; // loaded outside a ParaView application (e.g. plain VTK Python): nothing to do
    }
    Json::Value presets;
    if (!ParsePresets(presets))
    {
      return;
    }
    vtkSMSettings::GetInstance()->AddCollectionFromString(ArrayDefaults(presets), SettingsPriority);
    if (!OwnsSession())
    {
      return;
    }
    vtkSMTransferFunctionPresets* store = vtkSMTransferFunctionPresets::GetInstance();
    for (const Json::Value& p : presets)
    {
      const std::string name = p["Name"].asString();
      int index = -1;
      const Json::Value& existing = store->GetFirstPresetWithName(name.c_str(), index);
      if (index >= 0 && existing == p)
      {
        continue; // already there (presets persist in the user's settings)
      }
      if (index >= 0 && store->IsPresetBuiltin(static_cast<unsigned int>(index)))
      {
        continue; // never shadow a ParaView preset
      }
      if (index >= 0)
      {
        store->SetPreset(name.c_str(), p); // an older version of ours: update it
      }
      else
      {
        store->AddPreset(name.c_str(), p);
      }
    }
  }
};

const ColorMapRegistrar registrar;

} // namespace
